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

/// Rays per group of the 8-lane kernels (lane_simd.h), and sigma_a per exponential of
/// the tally's (ray_tally.h).
constexpr int width = 8;

/// How many fibers the nearest-fiber query of a ray leaving a fiber tests first: that
/// fiber's nearest neighbours, two blocks of 8.
constexpr int neighbours = 16;

/// Sections of up to this many fibers test every fiber for all lanes at once (cheaper
/// there than the per-ray lists of Fibers; bench/BENCHMARKS.md).
constexpr std::size_t all_lanes_fibers = 32;

/// The fibers as the kernels read them. Centres, radii, their squares and inverses, the
/// arrays padded to a multiple of 8 with fibers no ray hits (r2 = -1), and R_b^2: every
/// fiber lies in the disc of radius R_b about the origin.
///
/// Fibers are listed in blocks of 8: x[8], y[8], r2[8] (padded likewise), with their
/// indices id[8]. Per fiber i, its neighbours, nearest first, in two blocks
/// (neighbour_xyr2[i * 3 * neighbours], neighbour_id[i * neighbours]), and its reach: no
/// fiber outside the list is met within that distance of a point on fiber i (infinite
/// when the list holds every fiber); after the last fiber's, a list of no fibers.
///
/// For the first hit of a ray entering along +x: the fibers each horizontal strip
/// (strips of [-R_b, R_b], from strip_y0, 1 / height strip_inv_h) overlaps, in blocks
/// (strip_begin[k] to strip_begin[k + 1], at least two) in order of their leftmost
/// point, the block's first in strip_front (infinite for a block of padding).
struct Fibers {
    const float *x, *y, *r, *r2, *inv_r;
    int count, padded;
    bool lists;  ///< whether the lists below exist (else every fiber in all lanes)
    float bound2;
    const float* neighbour_xyr2;
    const std::int32_t* neighbour_id;
    const float* reach;
    float strip_y0, strip_inv_h;
    int strips;
    const std::int32_t* strip_begin;
    const float* strip_xyr2;
    const std::int32_t* strip_id;
    const float* strip_front;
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
/// chains of many rays overlap; a lane whose ray ends takes the next one. The nearest
/// fiber ahead: up to 32 fibers, each lane tests every fiber. Beyond, a ray leaving a
/// fiber tests that fiber's 16 nearest neighbours and a ray entering the thread the
/// fibers of its horizontal strip, 8 fibers per instruction, lane after lane; only where
/// that list cannot settle it (a wide gap crossed) are all fibers tested. That pays up
/// to about 1500 fibers (suits()).
///
/// Each ray draws its random numbers from a counter-based hash of its key (not from an
/// Rng): the result of a ray depends on its key alone, not on the rays beside it. The
/// same lanes trace the 3D path through rough fibers (trace_rough).
class LaneTracer {
public:
    /// The most fibers a section may have for the lane tracer to be the faster one
    /// (measured: faster at 1460 fibers, slower at 2670; bench/BENCHMARKS.md); larger
    /// packings use the grid tracer.
    static constexpr std::size_t max_fibers = 1500;
    static bool suits(const CircleGrid& grid) {
        return grid.fibers().size() <= max_fibers;
    }

    /// How the kernels find the nearest fiber ahead: per-ray lists beyond
    /// lanes::all_lanes_fibers fibers, or every fiber in all lanes at any size (the
    /// same paths, slower: a reference for tests and benchmarks).
    enum class Query { Lists, AllLanes };

    explicit LaneTracer(const CircleGrid& grid, Query query = Query::Lists);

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

    void build_neighbours(const std::vector<CircleGrid::Fiber>& fibers, float r_max);
    void build_strips(const std::vector<CircleGrid::Fiber>& fibers, float bound);

    std::vector<float> m_x, m_y, m_r, m_r2, m_inv_r;
    float m_bound2 = 0;
    std::vector<float> m_neighbour_xyr2, m_reach;
    std::vector<std::int32_t> m_neighbour_id;
    float m_strip_y0 = 0, m_strip_inv_h = 0;
    std::vector<std::int32_t> m_strip_begin, m_strip_id;
    std::vector<float> m_strip_xyr2, m_strip_front;
    float m_start = 0;  ///< entry x of every ray: well outside the thread
};

}  // namespace loom::sim2d
