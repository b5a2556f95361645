#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>
#include <vector>

#include <loom/sim2d/cross_section.h>
#ifdef __SSE2__
#include <immintrin.h>
#endif

namespace loom::sim2d {

namespace simd {
// Four-lane vectors (GCC vector extensions: arithmetic, comparisons and ?: per lane).
using f32x4 = float __attribute__((vector_size(16)));
using i32x4 = std::int32_t __attribute__((vector_size(16)));
inline f32x4 splat(float x) {
    return f32x4{x, x, x, x};
}
template <typename T>
inline auto load(const T* p) {
    using V = std::conditional_t<std::is_same_v<T, float>, f32x4, i32x4>;
    V v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
inline f32x4 vsqrt(f32x4 x) {
#ifdef __SSE2__
    return f32x4(_mm_sqrt_ps(__m128(x)));
#else
    return f32x4{std::sqrt(x[0]), std::sqrt(x[1]), std::sqrt(x[2]), std::sqrt(x[3])};
#endif
}
}  // namespace simd

/// \brief The acceleration structure of the 2D tracer: a uniform grid over the boundary's
/// bounding square whose cells list the fibers overlapping them, stored contiguously in
/// blocks of 8 (structure of arrays, float) so that one cell is tested with a few SIMD
/// instructions. Unused slots hold a circle that no ray can hit.
class CircleGrid {
public:
    static constexpr int block_width = 8;
    static constexpr float no_hit = std::numeric_limits<float>::infinity();

    /// \param fibers_per_cell Target average number of fibers per cell; sets the
    ///        resolution (a single fiber gives a single cell).
    explicit CircleGrid(const CrossSection& section, double fibers_per_cell = 6);

    struct Hit {
        float t = no_hit;  ///< distance along the unit direction; no_hit if none
        int fiber = -1;
    };

    /// \brief The nearest entry into a fiber along the ray o + t d, t > 0, skipping fiber
    /// \p exclude (the one the ray just left or reflected off, which a convex fiber
    /// cannot be hit by again). The origin must be outside every other fiber.
    Hit intersect(float ox, float oy, float dx, float dy, int exclude) const;

    /// The fibers in float: centre and radius, indexed like CrossSection::fibers.
    struct Fiber {
        float x, y, r;
    };
    const std::vector<Fiber>& fibers() const { return m_fibers; }
    int resolution() const { return m_n; }
    /// R: the grid spans [-R, R]^2.
    float extent() const { return -m_min; }
    /// Average number of filled slots per block (layout diagnostics for benchmarks).
    double block_fill() const;

private:
    struct alignas(32) Block {
        float cx[block_width], cy[block_width], r2[block_width];
        std::int32_t id[block_width];
    };

    void test_cell(int cell, float ox, float oy, float dx, float dy, int exclude,
                   Hit& best) const;

    std::vector<Fiber> m_fibers;
    std::vector<Block> m_blocks;
    std::vector<std::uint32_t>
        m_cell_begin;  ///< blocks of cell c: [begin[c], begin[c+1])
    float m_min = 0, m_cell = 1, m_inv_cell = 1;
    int m_n = 1;
};

inline void CircleGrid::test_cell(int cell, float ox, float oy, float dx, float dy,
                                  int exclude, Hit& best) const {
    // Entry distance t = q.d - sqrt((q.d)^2 - c), c = |q|^2 - r^2, q = centre - origin,
    // for a circle ahead (q.d > 0) with the origin outside (c >= 0). Four slots per
    // instruction; each lane keeps its own nearest hit, reduced at the end.
    using namespace simd;
    using V = f32x4;
    const V vox = splat(ox), voy = splat(oy), vdx = splat(dx), vdy = splat(dy);
    const i32x4 vexclude = {exclude, exclude, exclude, exclude};
    V lane_t = splat(no_hit);
    i32x4 lane_id = {-1, -1, -1, -1};
    for (std::uint32_t b = m_cell_begin[cell]; b < m_cell_begin[cell + 1]; ++b) {
        const Block& blk = m_blocks[b];
        for (int h = 0; h < block_width; h += 4) {
            V qx = load(blk.cx + h) - vox, qy = load(blk.cy + h) - voy;
            V qd = qx * vdx + qy * vdy;
            V c = qx * qx + qy * qy - load(blk.r2 + h);
            V disc = qd * qd - c;
            V root = qd - vsqrt(disc > 0 ? disc : splat(0));
            i32x4 id = load(blk.id + h);
            i32x4 ok =
                (disc >= 0) & (qd > 0) & (c >= 0) & (id != vexclude) & (root < lane_t);
            lane_t = ok ? root : lane_t;
            lane_id = ok ? id : lane_id;
        }
    }
    for (int k = 0; k < 4; ++k)
        if (lane_t[k] < best.t) best = {lane_t[k], lane_id[k]};
}

inline CircleGrid::Hit CircleGrid::intersect(float ox, float oy, float dx, float dy,
                                             int exclude) const {
    Hit best;
    if (m_n == 1) {
        test_cell(0, ox, oy, dx, dy, exclude, best);
        return best;
    }
    // Walk the cells along the ray (Amanatides & Woo 1987); a hit inside the current
    // cell's extent along the ray is nearer than anything in later cells.
    auto cell_of = [&](float v) {
        int i = int((v - m_min) * m_inv_cell);
        return i < 0 ? 0 : (i >= m_n ? m_n - 1 : i);
    };
    int ix = cell_of(ox), iy = cell_of(oy);
    const int step_x = dx > 0 ? 1 : -1, step_y = dy > 0 ? 1 : -1;
    const float inf = no_hit;
    const float inv_dx = dx != 0 ? 1 / dx : inf, inv_dy = dy != 0 ? 1 / dy : inf;
    float t_next_x =
        dx != 0 ? (m_min + float(ix + (dx > 0)) * m_cell - ox) * inv_dx : inf;
    float t_next_y =
        dy != 0 ? (m_min + float(iy + (dy > 0)) * m_cell - oy) * inv_dy : inf;
    const float dt_x = m_cell * (inv_dx > 0 ? inv_dx : -inv_dx);
    const float dt_y = m_cell * (inv_dy > 0 ? inv_dy : -inv_dy);
    for (;;) {
        test_cell(iy * m_n + ix, ox, oy, dx, dy, exclude, best);
        float t_exit = t_next_x < t_next_y ? t_next_x : t_next_y;
        if (best.t <= t_exit) return best;
        if (t_next_x < t_next_y) {
            ix += step_x;
            if (ix < 0 || ix >= m_n) return best;
            t_next_x += dt_x;
        } else {
            iy += step_y;
            if (iy < 0 || iy >= m_n) return best;
            t_next_y += dt_y;
        }
    }
}

/// \brief The unit outward normal (nx, ny) of fiber \p f at the point nearest (px, py),
/// which moves onto the circle so that rounding cannot accumulate along a path.
inline void snap_to_circle(const CircleGrid::Fiber& f, float& px, float& py, float& nx,
                           float& ny) {
    nx = px - f.x;
    ny = py - f.y;
    float inv = 1 / std::sqrt(nx * nx + ny * ny);
    nx *= inv;
    ny *= inv;
    px = f.x + f.r * nx;
    py = f.y + f.r * ny;
}

}  // namespace loom::sim2d
