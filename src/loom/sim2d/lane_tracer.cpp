#include <loom/sim2d/lane_tracer.h>

namespace loom::sim2d {

LaneTracer::LaneTracer(const CircleGrid& grid) : m_start(-2 * grid.extent()) {
    for (const CircleGrid::Fiber& f : grid.fibers()) {
        m_x.push_back(f.x);
        m_y.push_back(f.y);
        m_r.push_back(f.r);
        m_r2.push_back(f.r * f.r);
        m_inv_r.push_back(1 / f.r);
    }
}

lanes::Fibers LaneTracer::fibers() const {
    return {m_x.data(),  m_y.data(),     m_r.data(),
            m_r2.data(), m_inv_r.data(), int(m_x.size())};
}

lanes::Scene LaneTracer::scene(const Optics& optics, int max_interactions) const {
    return {fibers(),     m_start,          optics.eta,
            optics.eta_p, optics.cos_theta, max_interactions};
}

lanes::RoughScene LaneTracer::scene(const RoughOptics& optics,
                                    int max_interactions) const {
    return {fibers(),         m_start,          optics.eta,      optics.alpha,
            optics.sin_theta, optics.cos_theta, max_interactions};
}

bool LaneTracer::uses_avx2() {
    static const bool avx2 =
        __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    return avx2;
}

void LaneTracer::trace(const Optics& optics, const LaneRay* rays, std::size_t n,
                       RayPath* out, int max_interactions) const {
    const lanes::Scene s = scene(optics, max_interactions);
    if (uses_avx2())
        lanes::trace_avx2(s, rays, n, out);
    else
        lanes::trace_generic(s, rays, n, out);
}

void LaneTracer::trace_rough(const RoughOptics& optics, const LaneRay* rays,
                             std::size_t n, RoughRayPath* out,
                             int max_interactions) const {
    const lanes::RoughScene s = scene(optics, max_interactions);
    if (uses_avx2())
        lanes::trace_rough_avx2(s, rays, n, out);
    else
        lanes::trace_rough_generic(s, rays, n, out);
}

}  // namespace loom::sim2d
