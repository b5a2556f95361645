#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <loom/core/error.h>

namespace loom::fiber {

/// How fits and inversions treat a parameter (cf. Mitsuba's ParamFlags).
enum class ParamFlags : std::uint8_t {
    None = 0,
    /// Set by the material and never moved by a fit or an inversion (the fiber's eta).
    Fixed = 1,
    /// The energy of a lobe that crosses the fiber: photos see it times the chord's
    /// transmittance, so it trades off against sigma_a (the inversion moves it divided by
    /// an absorption factor, inverse/invert.cpp).
    Attenuated = 2,
    /// A cuticle-scale tilt: an inversion may hold it at its value (0: no tilt).
    Tilt = 4,
};

/// True if \p flags holds \p flag.
constexpr bool has_flag(ParamFlags flags, ParamFlags flag) {
    return (unsigned(flags) & unsigned(flag)) != 0;
}

/// \brief One scalar parameter of a model as an optimizer sees it: what a model's
/// for_each_param hands its visitor with the value (after Mitsuba's traverse).
struct ParamInfo {
    std::string_view name;  ///< unique within the model's parameters
    /// The box that fits and inversions search (its ends included), inside the range the
    /// model's constructor accepts.
    double lo = 0, hi = 0;
    double rate = 0.05;  ///< Adam's step in the unconstrained variable (fit/parameters.h)
    ParamFlags flags = ParamFlags::None;
};

/// \brief The name of channel \p i of an absorption sigma_a with \p N channels: "sigma_a"
/// for one (grey), "sigma_a_r", "sigma_a_g", "sigma_a_b" for three.
template <int N>
constexpr std::string_view sigma_a_name(int i) {
    static_assert(N == 1 || N == 3, "sigma_a is grey or RGB");
    constexpr std::string_view rgb[3] = {"sigma_a_r", "sigma_a_g", "sigma_a_b"};
    return N == 1 ? std::string_view("sigma_a") : rgb[i];
}

/// \brief The BCSDF that a parameter set of type P builds: `ModelOf<P>::type`. Each
/// model's header specialises it beside its class.
template <typename P>
struct ModelOf;
template <typename P>
using model_of_t = typename ModelOf<P>::type;

// The named parameter vector: the free (not Fixed) parameters of a parameter set P, in
// the order of its for_each_param(P&, f), which calls f(const ParamInfo&, Scalar&) once
// per scalar parameter.

/// Calls \p f(info, value) for every free parameter of \p params, in order.
template <typename P, typename F>
constexpr void for_each_free_param(P& params, F&& f) {
    for_each_param(params, [&](const ParamInfo& info, auto& value) {
        if (!has_flag(info.flags, ParamFlags::Fixed)) f(info, value);
    });
}

/// The number of free parameters of \p params.
template <typename P>
constexpr int free_parameter_count(P params) {
    int n = 0;
    for_each_free_param(params, [&](const ParamInfo&, const auto&) { ++n; });
    return n;
}

/// The free parameters of \p params, in order.
template <typename P>
std::vector<ParamInfo> free_parameters(P params) {
    std::vector<ParamInfo> out;
    for_each_free_param(params,
                        [&](const ParamInfo& info, const auto&) { out.push_back(info); });
    return out;
}

/// The names of the free parameters of \p params, in order.
template <typename P>
std::vector<std::string> parameter_names(P params) {
    std::vector<std::string> out;
    for_each_free_param(
        params, [&](const ParamInfo& info, const auto&) { out.emplace_back(info.name); });
    return out;
}

/// The values of the free parameters of \p params, in order.
template <typename P>
std::vector<typename P::Scalar> pack(P params) {
    std::vector<typename P::Scalar> out;
    for_each_free_param(
        params, [&](const ParamInfo&, const auto& value) { out.push_back(value); });
    return out;
}

/// \brief Sets the free parameters of \p params from \p x, one value each in pack()'s
/// order. Throws Error if \p x has another size.
template <typename P>
void unpack(P& params, std::span<const typename P::Scalar> x) {
    require(std::size_t(free_parameter_count(params)) == x.size(),
            "a parameter vector must hold one value per free parameter", "parameters");
    std::size_t i = 0;
    for_each_free_param(params, [&](const ParamInfo&, auto& value) { value = x[i++]; });
}

/// \brief Sets the parameter \p name of \p params (free or fixed) to \p value.
/// \return false if \p params has no parameter of that name.
template <typename P>
bool set_param(P& params, std::string_view name, const typename P::Scalar& value) {
    bool found = false;
    for_each_param(params, [&](const ParamInfo& info, auto& v) {
        if (info.name == name) v = value, found = true;
    });
    return found;
}

}  // namespace loom::fiber
