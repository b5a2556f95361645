#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <loom/sim2d/circle_grid.h>
#include <loom/sim2d/rough_tracer.h>
#include <loom/sim2d/tracer.h>

namespace loom::sim2d {

/// A ray for the lane tracer: its entry height and the key of its own random stream.
struct LaneRay {
    float y;
    std::uint32_t key_lo, key_hi;
};

namespace lanes {

/// The fibers as the kernels read them: centres, radii, their squares and inverses.
struct Fibers {
    const float *x, *y, *r, *r2, *inv_r;
    int count;
};

/// What the 2D kernels read: the fibers, where rays start, and the optics.
struct Scene {
    Fibers fibers;
    float start;
    float eta, eta_p, cos_theta;
    int max_interactions;
};

/// What the 3D kernels read (rough fibers, rough_tracer.h): the fibers, where rays
/// start, the fiber index, the GGX roughness and the incidence.
struct RoughScene {
    Fibers fibers;
    float start;
    float eta, alpha, sin_theta, cos_theta;
    int max_interactions;
};

void trace_avx2(const Scene& scene, const LaneRay* rays, std::size_t n, RayPath* out);
void trace_generic(const Scene& scene, const LaneRay* rays, std::size_t n, RayPath* out);
void trace_rough_avx2(const RoughScene& scene, const LaneRay* rays, std::size_t n,
                      RoughRayPath* out);
void trace_rough_generic(const RoughScene& scene, const LaneRay* rays, std::size_t n,
                         RoughRayPath* out);

}  // namespace lanes

/// \brief The 2D trace of trace_ray() with one ray per SIMD lane (8 lanes; AVX2 with FMA
/// where the CPU has them, else SSE2, chosen at run time: the same distribution, and on
/// each kind of CPU the same bits at any thread count): every lane
/// takes the same step each round, branch-free with per-lane masks, so the dependent
/// chains of many rays overlap. The nearest fiber is found by testing every fiber of
/// the section for all lanes at once (no grid: lanes walk different cells), which pays
/// up to a few hundred fibers (suits()); a lane whose ray ends takes the next one.
///
/// Each ray draws its random numbers from a counter-based hash of its key (not from an
/// Rng): the result of a ray depends on its key alone, not on the rays beside it. The
/// same lanes trace the 3D path through rough fibers (trace_rough).
class LaneTracer {
public:
    /// The most fibers a section may have for the lane tracer to be the faster one
    /// (bench/BENCHMARKS.md); larger packings use the grid tracer.
    static constexpr std::size_t max_fibers = 320;
    static bool suits(const CircleGrid& grid) {
        return grid.fibers().size() <= max_fibers;
    }

    explicit LaneTracer(const CircleGrid& grid);

    /// Traces \p n rays entering along +x at heights rays[i].y, writing out[i] (as
    /// trace_ray() would, in distribution).
    void trace(const Optics& optics, const LaneRay* rays, std::size_t n, RayPath* out,
               int max_interactions) const;

    /// The same through rough fibers in 3D: trace_rough_ray(), in distribution.
    void trace_rough(const RoughOptics& optics, const LaneRay* rays, std::size_t n,
                     RoughRayPath* out, int max_interactions) const;

    /// Whether the AVX2 (and FMA) kernel runs on this CPU (else the SSE2 one).
    static bool uses_avx2();

    /// What trace() and trace_rough() hand a kernel (to call one kernel directly).
    lanes::Scene scene(const Optics& optics, int max_interactions) const;
    lanes::RoughScene scene(const RoughOptics& optics, int max_interactions) const;

private:
    lanes::Fibers fibers() const;

    std::vector<float> m_x, m_y, m_r, m_r2, m_inv_r;
    float m_start = 0;  ///< entry x of every ray: well outside the thread
};

}  // namespace loom::sim2d
