#include <cmath>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/fit/parameters.h>

namespace loom::fit {

double to_unconstrained(const ParameterSpec& spec, double x) {
    if (!(std::isfinite(x) && x > spec.lo && x < spec.hi))
        throw Error(fmt::format("initial value {} of {} is not inside ({}, {})", x,
                                spec.name, spec.lo, spec.hi),
                    "fit");
    if (spec.hi < Infinity && spec.lo > -Infinity) {
        double t = (x - spec.lo) / (spec.hi - spec.lo);
        return std::log(t / (1 - t));
    }
    if (spec.lo > -Infinity) return std::log(x - spec.lo);
    return x;
}

std::vector<double> values(std::span<const ParameterSpec> specs,
                           std::span<const double> u) {
    LOOM_DCHECK(specs.size() == u.size());
    std::vector<double> x(specs.size());
    for (size_t i = 0; i < specs.size(); ++i) x[i] = from_unconstrained(specs[i], u[i]);
    return x;
}

}  // namespace loom::fit
