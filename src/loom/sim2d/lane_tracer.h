#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <loom/sim2d/circle_grid.h>
#include <loom/sim2d/tracer.h>

namespace loom::sim2d {

/// A ray for the lane tracer: its entry height and the key of its own random stream.
struct LaneRay {
    float y;
    std::uint32_t key_lo, key_hi;
};

/// \brief The 2D trace of trace_ray() with one ray per SIMD lane (8 lanes; AVX2 where
/// the CPU has it, else SSE2, chosen at run time, the same bits either way): every lane
/// takes the same step each round, branch-free with per-lane masks, so the dependent
/// chains of many rays overlap. The nearest fiber is found by testing every fiber of
/// the section for all lanes at once (no grid: lanes walk different cells), which pays
/// up to a few hundred fibers (suits()); a lane whose ray ends takes the next one.
///
/// Each ray draws its random numbers from a counter-based hash of its key (not from an
/// Rng): the result of a ray depends on its key alone, not on the rays beside it.
class LaneTracer {
public:
    /// The most fibers a section may have for the lane tracer to be the faster one
    /// (bench/BENCHMARKS.md); larger packings use the grid tracer.
    static constexpr std::size_t max_fibers = 256;
    static bool suits(const CircleGrid& grid) {
        return grid.fibers().size() <= max_fibers;
    }

    explicit LaneTracer(const CircleGrid& grid);

    /// Traces \p n rays entering along +x at heights rays[i].y, writing out[i] (as
    /// trace_ray() would, in distribution).
    void trace(const Optics& optics, const LaneRay* rays, std::size_t n, RayPath* out,
               int max_interactions) const;

    /// Whether the AVX2 kernel runs on this CPU (else the SSE2 one).
    static bool uses_avx2();

private:
    std::vector<float> m_x, m_y, m_r, m_r2, m_inv_r;
    float m_start = 0;  ///< entry x of every ray: well outside the thread
};

namespace lanes {

/// What the kernels read: the fibers as arrays, and the optics.
struct Scene {
    const float *x, *y, *r, *r2, *inv_r;  ///< centres, radii, their squares and inverses
    int fibers;
    float start;
    float eta, eta_p, cos_theta;
    int max_interactions;
};

void trace_avx2(const Scene& scene, const LaneRay* rays, std::size_t n, RayPath* out);
void trace_generic(const Scene& scene, const LaneRay* rays, std::size_t n, RayPath* out);

}  // namespace lanes

}  // namespace loom::sim2d
