#pragma once

// The parameters an inversion moves, for any fiber model of the registry (fiber/
// parameters.h): which of a model's parameters are free, how they map to Adam's and
// Levenberg-Marquardt's unconstrained variables, and back.

#include <algorithm>
#include <cmath>
#include <span>
#include <string>
#include <vector>

#include <loom/fiber/parameters.h>
#include <loom/fiber/thread.h>
#include <loom/fit/parameters.h>

namespace loom::inverse {

/// \brief Calls \p f(info, value) for every parameter of \p params an inversion moves:
/// the free ones, and the index eta (fixed by default) if \p free_eta.
template <typename P, typename F>
constexpr void for_each_inverted_param(P& params, bool free_eta, F&& f) {
    fiber::for_each_param(params, [&](const fiber::ParamInfo& info, auto& value) {
        if (!fiber::has_flag(info.flags, fiber::ParamFlags::Fixed)
            || (free_eta && info.name == "eta"))
            f(info, value);
    });
}

/// The number of parameters for_each_inverted_param() visits.
template <typename P>
constexpr int inverted_count(P params, bool free_eta) {
    int n = 0;
    for_each_inverted_param(params, free_eta, [&](const auto&, const auto&) { ++n; });
    return n;
}

/// \brief e^{2 mean(sigma_a)}: photos determine the transmitted lobes' lambda_p
/// e^{-sigma_a l} with a chord l near 2 much better than either factor (the two trade off
/// along a long, shallow valley). Moving lambda_p / transmitted_scale instead turns that
/// valley into (nearly) the sigma_a axes, which Adam's per-coordinate steps follow fast.
template <typename T>
T transmitted_scale(const Spectrum<T, 3>& sigma_a) {
    using std::exp;
    return exp(T(2.0 / 3.0) * (sigma_a[0] + sigma_a[1] + sigma_a[2]));
}

/// \brief The inverted parameters of \p params with their bounds, the attenuated ones
/// (fiber::ParamFlags::Attenuated) moved divided by transmitted_scale, what the photos
/// determine best.
template <typename P>
std::vector<fit::ParameterSpec> parameter_specs(P params, bool free_eta) {
    const double transmitted = transmitted_scale(params.sigma_a);
    std::vector<fit::ParameterSpec> specs;
    for_each_inverted_param(params, free_eta, [&](const fiber::ParamInfo& p, double x) {
        if (fiber::has_flag(p.flags, fiber::ParamFlags::Attenuated)) x /= transmitted;
        specs.push_back({std::string(p.name), x, p.lo, p.hi, p.rate});
    });
    return specs;
}

/// The unconstrained starting point of \p specs, each initial value moved just inside
/// its box (a value on a bound cannot leave it: the logit map is flat there).
inline std::vector<double> unconstrained_start(
    std::span<const fit::ParameterSpec> specs) {
    std::vector<double> u;
    for (const fit::ParameterSpec& p : specs)
        u.push_back(
            fit::to_unconstrained(p, std::clamp(p.initial, p.lo + 1e-6, p.hi - 1e-6)));
    return u;
}

/// \brief The parameters at unconstrained \p u, as scalars of type T (Dual: d / du):
/// \p base with its inverted parameters replaced (parameter_specs()'s inverse).
template <typename T, typename P>
auto params_at(std::span<const fit::ParameterSpec> specs, std::span<const T> u,
               const P& base, bool free_eta) {
    auto params = fiber::cast_params<T>(base);
    std::size_t i = 0;
    for_each_inverted_param(params, free_eta, [&](const fiber::ParamInfo&, T& value) {
        value = fit::from_unconstrained(specs[i], u[i]);
        ++i;
    });
    const T transmitted = transmitted_scale(params.sigma_a);
    for_each_inverted_param(params, free_eta, [&](const fiber::ParamInfo& p, T& value) {
        if (fiber::has_flag(p.flags, fiber::ParamFlags::Attenuated))
            value = value * transmitted;
    });
    return params;
}

/// \brief The inverted parameters of \p params, in for_each_inverted_param's order.
template <typename P>
std::vector<typename P::Scalar> inverted_values(P params, bool free_eta) {
    std::vector<typename P::Scalar> out;
    for_each_inverted_param(
        params, free_eta, [&](const auto&, const auto& value) { out.push_back(value); });
    return out;
}

/// \brief \p t with scale factors of \p form: eq. 5's coefficients start out as the
/// constant lambdas (lambda_2 = 1 / r2b), constants as eq. 5 at normal incidence.
inline fiber::ThreadParams<double, 3> with_scale_form(fiber::ThreadParams<double, 3> t,
                                                      fiber::ScaleForm form) {
    fiber::ScaleFactors<double>& f = t.scale;
    if (f.form == form) return t;
    if (form == fiber::ScaleForm::Eq5) {
        f.r0a = f.r0b = f.r2a = f.r2c = 0;
        f.r0c = f.lambda[0];
        f.r1a = f.lambda[1];
        f.r2b = 1 / std::max(f.lambda[2], 0.01);
    } else {
        f.lambda = f(1.0);
    }
    f.form = form;
    return t;
}

}  // namespace loom::inverse
