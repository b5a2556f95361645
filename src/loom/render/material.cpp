#include <loom/fiber/fiber_frame.h>
#include <loom/render/material.h>

namespace loom::render {

namespace {

/// The frame of a two-sided surface BSDF: z flipped to wo's side.
Frame<float> facing(const Frame<float>& f, const Vec3f& wo) {
    if (dot(wo, f.z) >= 0) return f;
    return {f.x, -f.y, -f.z};
}

}  // namespace

bool is_delta(const Material& m) {
    if (std::holds_alternative<Dielectric>(m)) return true;
    if (const Conductor* c = std::get_if<Conductor>(&m)) return c->alpha == 0;
    return false;
}

RGB eval(const Material& m, const ShadingFrame& s, const Vec3f& wo, const Vec3f& wi) {
    return std::visit(
        [&](const auto& bsdf) -> RGB {
            using T = std::decay_t<decltype(bsdf)>;
            if constexpr (std::is_same_v<T, FiberMaterial>) {
                const Vec3f lo = s.frame.to_local(wo);
                return fiber::eval(bsdf.model, fiber::offset_h(lo), lo,
                                   s.frame.to_local(wi));
            } else if constexpr (std::is_same_v<T, Dielectric>) {
                return RGB(0);
            } else {
                const Frame<float> f = facing(s.frame, wo);
                return bsdf.eval(f.to_local(wo), f.to_local(wi));
            }
        },
        m);
}

float pdf(const Material& m, const ShadingFrame& s, const Vec3f& wo, const Vec3f& wi) {
    return std::visit(
        [&](const auto& bsdf) -> float {
            using T = std::decay_t<decltype(bsdf)>;
            if constexpr (std::is_same_v<T, FiberMaterial>) {
                const Vec3f lo = s.frame.to_local(wo);
                return fiber::pdf(bsdf.model, fiber::offset_h(lo), lo,
                                  s.frame.to_local(wi));
            } else if constexpr (std::is_same_v<T, Dielectric>) {
                return 0.0f;
            } else {
                const Frame<float> f = facing(s.frame, wo);
                return bsdf.pdf(f.to_local(wo), f.to_local(wi));
            }
        },
        m);
}

std::optional<MaterialSample> sample(const Material& m, const ShadingFrame& s,
                                     const Vec3f& wo, float uc, Point2f u) {
    return std::visit(
        [&](const auto& bsdf) -> std::optional<MaterialSample> {
            using T = std::decay_t<decltype(bsdf)>;
            if constexpr (std::is_same_v<T, FiberMaterial>) {
                const Vec3f lo = s.frame.to_local(wo);
                auto r = fiber::sample(bsdf.model, fiber::offset_h(lo), lo, uc, u);
                if (!r || !(r->pdf > 0)) return std::nullopt;
                return MaterialSample{s.frame.to_world(r->wi), r->value / r->pdf, r->pdf,
                                      false};
            } else {
                // The dielectric keeps its orientation (inside and outside differ).
                const Frame<float> f =
                    std::is_same_v<T, Dielectric> ? s.frame : facing(s.frame, wo);
                auto r = bsdf.sample(f.to_local(wo), uc, u);
                if (!r) return std::nullopt;
                return MaterialSample{f.to_world(r->wi), r->weight, r->pdf, r->delta};
            }
        },
        m);
}

}  // namespace loom::render
