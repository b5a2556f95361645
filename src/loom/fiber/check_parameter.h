#pragma once

#include <cmath>
#include <string>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/math/scalar.h>

namespace loom::fiber {

/// Throws Error("<name> = <x> is outside [lo, hi]", where) unless x is finite and in
/// range.
template <typename T>
void check_parameter(const std::string& name, const T& x, double lo, double hi,
                     const char* where) {
    double v = double(value_of(x));
    if (!(std::isfinite(v) && v >= lo && v <= hi))
        throw Error(fmt::format("{} = {} is outside [{}, {}]", name, v, lo, hi), where);
}

}  // namespace loom::fiber
