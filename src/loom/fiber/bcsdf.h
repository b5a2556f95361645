#pragma once

#include <string>
#include <type_traits>
#include <utility>
#include <variant>

#include <loom/fiber/chiang.h>
#include <loom/fiber/thread.h>

namespace loom::fiber {

/// \brief The closed list of fiber-level scattering models a renderer or an analysis can
/// hold, in RGB at Loom's Float precision (lajolla's std::variant pattern). To add a
/// model: its header (the class with its `name`, its parameters with for_each_param,
/// cast_params and ModelOf), its alternative here, and its io entry (FiberModelIo in
/// io/fiber_models.h); the dispatchers below, the scene builder, the messages that list
/// the models and the generic inversion code then cover it.
using Bcsdf = std::variant<ChiangBcsdf<Float, 3>, ThreadBcsdf<Float, 3>>;
using BcsdfSampleRgb = BcsdfSample<Float, 3>;

/// \brief Calls \p f(std::type_identity<M>{}) for every model M of Bcsdf, in its order:
/// what generic code (the io registry, messages that list the models) iterates over.
template <typename F>
constexpr void for_each_model(F&& f) {
    [&]<std::size_t... I>(std::index_sequence<I...>) {
        (f(std::type_identity<std::variant_alternative_t<I, Bcsdf>>{}), ...);
    }
    (std::make_index_sequence<std::variant_size_v<Bcsdf>>{});
}

/// The models' names for a message: "hair or thread" ("a, b or c" for three).
inline std::string model_names() {
    std::string out;
    std::size_t i = 0;
    for_each_model([&](auto model) {
        if (i > 0) out += i + 1 < std::variant_size_v<Bcsdf> ? ", " : " or ";
        out += decltype(model)::type::name;
        ++i;
    });
    return out;
}

/// \brief The model that \p params (any scalar type) builds, at Float precision. Throws
/// loom::Error naming the first parameter out of range.
template <typename P>
Bcsdf make_bcsdf(const P& params) {
    const auto p = cast_params<Float>(params);
    return model_of_t<std::remove_const_t<decltype(p)>>(p);
}

/// The projected BCSDF of \p model (see ChiangBcsdf::eval for the meaning).
inline RGB eval(const Bcsdf& model, Float h, const Vec3f& wo, const Vec3f& wi) {
    return std::visit([&](const auto& m) { return m.eval(h, wo, wi); }, model);
}

/// A direction from \p model's sampling routine; nullopt if it carries no energy.
inline std::optional<BcsdfSampleRgb> sample(const Bcsdf& model, Float h, const Vec3f& wo,
                                            Float uc, Point2f u) {
    return std::visit([&](const auto& m) { return m.sample(h, wo, uc, u); }, model);
}

/// The solid-angle density of sample().
inline Float pdf(const Bcsdf& model, Float h, const Vec3f& wo, const Vec3f& wi) {
    return std::visit([&](const auto& m) { return m.pdf(h, wo, wi); }, model);
}

}  // namespace loom::fiber
