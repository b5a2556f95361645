#pragma once

#include <cmath>
#include <string>
#include <type_traits>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/math/scalar.h>

namespace loom::fiber {

/// Throws Error("<name> = <x> is outside [lo, hi]", where) unless x is finite and in
/// range. The bounds are compared as x's own precision holds them: a parameter at the
/// bound 0.01 of a double search box is 0.0099999998 once it is a float, and so is the
/// float bound.
template <typename T>
void check_parameter(const std::string& name, const T& x, double lo, double hi,
                     const char* where) {
    using S = std::decay_t<decltype(value_of(x))>;
    const double v = double(value_of(x));
    if (!(std::isfinite(v) && v >= double(S(lo)) && v <= double(S(hi))))
        throw Error(fmt::format("{} = {} is outside [{}, {}]", name, v, lo, hi), where);
}

}  // namespace loom::fiber
