#pragma once

#include <span>
#include <string>
#include <vector>

#include <loom/math/scalar.h>

namespace loom::fit {

/// \brief One named parameter of a fit, with its bounds and its Adam learning rate.
///
/// Adam moves an unconstrained variable u; the parameter is x(u):
///   both bounds finite:  x = lo + (hi - lo) sigmoid(u)   (logit map)
///   only lo finite:      x = lo + exp(u)                   (log map)
///   unbounded:           x = u
/// so every step of Adam lands inside the bounds.
struct ParameterSpec {
    std::string name;
    double initial = 0;  ///< strictly inside the bounds
    double lo = -Infinity;
    double hi = Infinity;
    double learning_rate = 0.05;  ///< per step, in the unconstrained variable
};

/// u for a value x strictly inside the bounds of \p spec. Throws Error otherwise.
double to_unconstrained(const ParameterSpec& spec, double x);

/// x(u) for \p spec, on any scalar type (Dual numbers carry du through the map).
template <typename T>
T from_unconstrained(const ParameterSpec& spec, const T& u) {
    using std::exp;
    if (spec.hi < Infinity && spec.lo > -Infinity)
        return T(spec.lo) + T(spec.hi - spec.lo) / (T(1) + exp(T(-u)));
    if (spec.lo > -Infinity) return T(spec.lo) + exp(u);
    return u;
}

/// The parameter values for unconstrained variables \p u.
std::vector<double> values(std::span<const ParameterSpec> specs,
                           std::span<const double> u);

}  // namespace loom::fit
