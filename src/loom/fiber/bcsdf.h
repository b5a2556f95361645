#pragma once

#include <variant>

#include <loom/fiber/chiang.h>
#include <loom/fiber/thread.h>

namespace loom::fiber {

/// \brief The closed list of fiber-level scattering models a renderer or an analysis can
/// hold, in RGB at Loom's Float precision. To add a model, add it here; the dispatchers
/// below then cover it (lajolla's std::variant pattern).
using Bcsdf = std::variant<ChiangBcsdf<Float, 3>, ThreadBcsdf<Float, 3>>;
using BcsdfSampleRgb = BcsdfSample<Float, 3>;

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
