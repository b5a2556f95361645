#include <loom/render/direct_lighting.h>

namespace loom::render {

DirectLighting::DirectLighting(const Scene& scene, const TwoScaleWalk& walk)
    : m_walk(walk), m_emitters(scene) {}

std::optional<EmitterSample> DirectLighting::sample_visible(const WalkRay& ray,
                                                            const HitPoint& v,
                                                            float select,
                                                            Point2f u) const {
    std::optional<EmitterSample> e = m_emitters.sample(v.p, select, u);
    if (e && !m_walk.visible(ray, v, e->wi, e->distance)) e.reset();
    return e;
}

RGB DirectLighting::estimate(const WalkRay& ray, const HitPoint& v, const Material& m,
                             const Vec3f& wo, const RGB& beta, Rng& rng) const {
    if (is_delta(m) || m_emitters.empty()) return RGB(0);
    const float us = rng.uniform_float();
    const Point2f ul{rng.uniform_float(), rng.uniform_float()};
    const std::optional<EmitterSample> e = m_emitters.sample(v.p, us, ul);
    if (!e) return RGB(0);
    // The material first: a black one needs no shadow ray.
    const RGB f = eval(m, v.shading, wo, e->wi);
    if (f.is_black() || !m_walk.visible(ray, v, e->wi, e->distance)) return RGB(0);
    return beta * f * e->radiance
           * (e->delta ? 1.0f
                       : mis_weight_over_pdf(e->pdf, pdf(m, v.shading, wo, e->wi)));
}

float DirectLighting::environment_weight(const Vec3f& d, float prev_pdf) const {
    return prev_pdf == 0 ? 1.0f
                         : power_heuristic(prev_pdf, m_emitters.environment_pdf(d));
}

float DirectLighting::area_weight(int shape, const Point3f& prev_p, const HitPoint& v,
                                  float prev_pdf) const {
    return prev_pdf == 0 ? 1.0f
                         : power_heuristic(
                             prev_pdf, m_emitters.area_pdf(shape, prev_p, v.p, v.front));
}

}  // namespace loom::render
