#pragma once

// What the lane tracer's kernels share (lane_kernel.h, rough_lane_kernel.h): 8-lane
// vectors (GCC vector extensions; AVX where the file is built for it), masks, the
// counter-based random numbers, Fresnel, the snap onto a circle and the nearest-fiber
// query. Only correctly rounded operations (no reciprocal estimates, whose bits differ
// between CPU makers), so a kernel computes the same bits on every CPU it runs on.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>

#ifdef __SSE2__
#include <immintrin.h>
#endif

#include <loom/sim2d/lane_tracer.h>

namespace loom::sim2d::lanes {
namespace {

constexpr int W = width;
using V = float __attribute__((vector_size(32)));
using I = std::int32_t __attribute__((vector_size(32)));
using U = std::uint32_t __attribute__((vector_size(32)));

V splat(float x) {
    return V{x, x, x, x, x, x, x, x};
}
I splat_i(std::int32_t x) {
    return I{x, x, x, x, x, x, x, x};
}

V vsqrt(V x) {
#if defined(__AVX__)
    return V(_mm256_sqrt_ps(__m256(x)));
#elif defined(__SSE2__)
    __m128 lo, hi;
    __builtin_memcpy(&lo, &x, 16);
    __builtin_memcpy(&hi, reinterpret_cast<const char*>(&x) + 16, 16);
    lo = _mm_sqrt_ps(lo);
    hi = _mm_sqrt_ps(hi);
    V r;
    __builtin_memcpy(&r, &lo, 16);
    __builtin_memcpy(reinterpret_cast<char*>(&r) + 16, &hi, 16);
    return r;
#else
    V r;
    for (int l = 0; l < W; ++l) r[l] = __builtin_sqrtf(x[l]);
    return r;
#endif
}

V vmax(V a, V b) {
    return a > b ? a : b;
}

/// One bit per lane whose mask is set.
unsigned bits(I m) {
#if defined(__AVX__)
    return unsigned(_mm256_movemask_ps(__m256(m)));
#else
    unsigned b = 0;
    for (int l = 0; l < W; ++l) b |= unsigned(m[l] < 0) << l;
    return b;
#endif
}

bool any(I m) {
    return bits(m) != 0;
}

/// A 32-bit integer hash (Wellons' lowbias32).
U mix(U x) {
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}

/// The counter-th uniform number in [0, 1) of the streams keyed (lo, hi).
V uniform(U lo, U hi, U counter) {
    const U x = mix(mix(lo ^ (counter * 0x9e3779b9u)) ^ hi);
    return __builtin_convertvector(I(x >> 8), V) * 0x1p-24f;
}

/// \brief Whether the uniform numbers \p u choose reflection at a dielectric interface
/// of relative index \p eta > 1 (fresnel_dielectric), given both cosines of the 3D
/// direction to the normal: \p cos_out on the outer side and \p cos_in inside (the
/// incident one and the refracted one, whichever way the ray goes). u < F is compared as
/// u * den < num (den > 0), so that F's two quotients cost no division, and neither
/// cosine needs a square root here: the kernels have them from the 2D refraction
/// (see bravais_cosine_scale).
I fresnel_reflects(V u, V cos_out, V cos_in, float eta) {
    const V a = eta * cos_out - cos_in, b = eta * cos_out + cos_in;  // parallel: a / b
    const V c = cos_out - eta * cos_in, d = cos_out + eta * cos_in;  // perpendicular
    return u * (b * b * (d * d) * 2) < a * a * (d * d) + c * c * (b * b);
}

/// \brief kappa with cos_3d = kappa * cos_2d for the cosine, inside the fiber, of a
/// refracted direction: with the fiber tilted by theta to the incident plane, Bravais'
/// index eta' = sqrt(eta^2 - sin^2 theta) / cos theta refracts the in-plane direction,
/// and 1 - (1 - cos^2 theta c^2) / eta^2 = (cos theta eta' / eta)^2 (1 - (1 - c^2) /
/// eta'^2) for the outer 2D cosine c: so kappa = cos theta eta' / eta (1 at theta = 0).
float bravais_cosine_scale(float cos_theta, float eta_p, float eta) {
    return cos_theta * eta_p / eta;
}

/// The unit outward normal of the circle (cx, cy) of radius r (1 / r: inv_r) at the
/// point (px, py), which lies on it up to rounding, and the point moved onto the circle
/// (snap_to_circle): the normal (p - c) / r made unit by one Newton step, exact to
/// float rounding, without the latency of a square root and a division.
void snap(V cx, V cy, V r, V inv_r, V& px, V& py, V& nx, V& ny) {
    nx = (px - cx) * inv_r;
    ny = (py - cy) * inv_r;
    const V fix = 1.5f - 0.5f * (nx * nx + ny * ny);
    nx *= fix;
    ny *= fix;
    px = cx + r * nx;
    py = cy + r * ny;
}

V load(const float* p) {
    V v;
    __builtin_memcpy(&v, p, sizeof v);
    return v;
}

/// The smallest of the 8 values (none NaN).
float hmin(V v) {
#if defined(__AVX__)
    const __m256 w = __m256(v);
    __m128 m = _mm_min_ps(_mm256_castps256_ps128(w), _mm256_extractf128_ps(w, 1));
    m = _mm_min_ps(m, _mm_movehl_ps(m, m));
    m = _mm_min_ss(m, _mm_shuffle_ps(m, m, 1));
    return _mm_cvtss_f32(m);
#else
    float m = v[0];
    for (int l = 1; l < W; ++l) m = v[l] < m ? v[l] : m;
    return m;
#endif
}

constexpr float inf = std::numeric_limits<float>::infinity();

/// The distance along the ray (origin o, unit in-plane direction d) to where it enters
/// each of 8 circles (centres x, y, squared radii r2), infinite where it does not:
/// root = qd - sqrt(r^2 - (q x d)^2) (q from the origin to the centre) is NaN where the
/// ray misses and positive only for a circle ahead with the origin outside it (qd^2 +
/// (q x d)^2 = |q|^2 > r^2), so one comparison stands for those three tests.
V entry(V x, V y, V r2, V ox, V oy, V dx, V dy) {
    const V qx = x - ox, qy = y - oy;
    const V qd = qx * dx + qy * dy, cross = qx * dy - qy * dx;
    const V root = qd - vsqrt(r2 - cross * cross);
    return root > 0 ? root : splat(inf);
}

/// The nearest fiber ahead of each lane's ray, skipping fiber \p exclude: its distance
/// in \p best (infinite if none) and index in \p id (-1 if none). Every fiber is tested
/// in all lanes, in two accumulators (even and odd fibers) so that two
/// compare-and-select chains overlap; on a tie, the lower fiber index.
void nearest_all_lanes(const Fibers& f, V ox, V oy, V dx, V dy, I exclude, V& best,
                       I& id) {
    V best0 = splat(inf), best1 = splat(inf);
    I id0 = splat_i(-1), id1 = splat_i(-1);
    const auto test = [&](int j, I jv, V& b, I& k) {
        const V e = entry(splat(f.x[j]), splat(f.y[j]), splat(f.r2[j]), ox, oy, dx, dy);
        const I ok = ~(exclude == jv) & (e < b);
        b = ok ? e : b;
        k = ok ? jv : k;
    };
    int j = 0;
    I jv = splat_i(0);
    for (; j + 1 < f.count; j += 2, jv += 2) {
        test(j, jv, best0, id0);
        test(j + 1, jv + 1, best1, id1);
    }
    if (j < f.count) test(j, jv, best0, id0);
    const I second = (best1 < best0) | ((best1 == best0) & (id1 < id0) & (id1 >= 0));
    best = second ? best1 : best0;
    id = second ? id1 : id0;
}

struct Hit {
    float t;
    int id;  ///< -1: none
};

constexpr Hit no_hit{inf, -1};

I load_i(const std::int32_t* p) {
    I v;
    __builtin_memcpy(&v, p, sizeof v);
    return v;
}

/// Of the fibers of the 8-fiber blocks \p first to \p last (x[8], y[8], r2[8] each,
/// indices in \p ids), the one a ray along +x from x = \p x0 enters first (in-plane
/// direction (dx, 0), dx > 0 and 1 up to rounding). The blocks come in increasing order
/// of their fibers' leftmost points, the block's first in \p front: along +x a fiber is
/// entered no nearer than that, so the search stops at the first block that starts
/// beyond the best hit.
Hit nearest_in_strip(const float* first, const float* last, const std::int32_t* ids,
                     const float* front, float x0, V ox, V oy, V dx, V dy) {
    const float inv_dx = 1 / dx[0];
    V best = splat(inf);
    I which = splat_i(-1);
    float t = inf;
    for (const float* p = first; p != last && t > (*front++ - x0) * inv_dx;
         p += 24, ids += 8) {
        const V e = entry(load(p), load(p + 8), load(p + 16), ox, oy, dx, dy);
        const I nearer = e < best;
        best = nearer ? e : best;
        which = nearer ? load_i(ids) : which;
        t = hmin(best);
    }
    if (t == inf) return no_hit;
    return {t, which[__builtin_ctz(bits(best == t))]};
}

/// The nearest fiber ahead of one ray, skipping fiber \p exclude (-1: none), where its
/// neighbours (nearest()) did not settle it: for a ray entering along +x from outside
/// (in-plane direction (dx, 0), dx > 0) among the fibers of its strip, else among all
/// fibers, 8 at a time. On a tie, the first in the order tested.
Hit nearest_one(const Fibers& f, float ox, float oy, float dx, float dy, int exclude) {
    const V vox = splat(ox), voy = splat(oy), vdx = splat(dx), vdy = splat(dy);
    if (exclude < 0 && dy == 0 && dx > 0) {
        const float v = (oy - f.strip_y0) * f.strip_inv_h;
        if (!(v >= 0 && v < float(f.strips))) return no_hit;
        const int k = int(v);
        const std::ptrdiff_t b0 = f.strip_begin[k], b1 = f.strip_begin[k + 1];
        return nearest_in_strip(f.strip_xyr2 + b0 * 24, f.strip_xyr2 + b1 * 24,
                                f.strip_id + b0 * 8, f.strip_front + b0, ox, vox, voy,
                                vdx, vdy);
    }
    V best = splat(inf);
    I which = splat_i(-1), index{0, 1, 2, 3, 4, 5, 6, 7};
    const I skip = splat_i(exclude);
    for (int j = 0; j < f.padded; j += 8, index += 8) {
        const V e =
            entry(load(f.x + j), load(f.y + j), load(f.r2 + j), vox, voy, vdx, vdy);
        const I nearer = (e < best) & (index != skip);
        best = nearer ? e : best;
        which = nearer ? index : which;
    }
    const float t = hmin(best);
    if (t == inf) return no_hit;
    return {t, which[__builtin_ctz(bits(best == t))]};
}

/// Lane l of \p v in every lane.
V broadcast(V v, int l) {
#if defined(__AVX2__)
    return V(_mm256_permutevar8x32_ps(__m256(v), _mm256_set1_epi32(l)));
#else
    return splat(v[l]);
#endif
}

/// The 8 x 8 matrix of rows \p m transposed in place.
void transpose(V* m) {
#if defined(__AVX__)
    __m256 t[8], u[8];
    for (int k = 0; k < 8; k += 2) {
        t[k] = _mm256_unpacklo_ps(__m256(m[k]), __m256(m[k + 1]));
        t[k + 1] = _mm256_unpackhi_ps(__m256(m[k]), __m256(m[k + 1]));
    }
    for (int k = 0; k < 8; k += 4) {
        u[k] = _mm256_shuffle_ps(t[k], t[k + 2], 0x44);
        u[k + 1] = _mm256_shuffle_ps(t[k], t[k + 2], 0xee);
        u[k + 2] = _mm256_shuffle_ps(t[k + 1], t[k + 3], 0x44);
        u[k + 3] = _mm256_shuffle_ps(t[k + 1], t[k + 3], 0xee);
    }
    for (int k = 0; k < 4; ++k) {
        m[k] = V(_mm256_permute2f128_ps(u[k], u[k + 4], 0x20));
        m[k + 4] = V(_mm256_permute2f128_ps(u[k], u[k + 4], 0x31));
    }
#else
    for (int r = 0; r < W; ++r)
        for (int c = r + 1; c < W; ++c) {
            const float x = m[r][c];
            m[r][c] = m[c][r];
            m[c][r] = x;
        }
#endif
}

/// The nearest fiber ahead of the ray of each lane in \p want, skipping fiber \p exclude
/// (-1: none), on which the ray starts: its distance in \p best (infinite if none) and
/// index in \p id (-1 if none). Without lists (Fibers), every fiber in all lanes.
/// With them, each lane's ray first tests a list of 16 fibers that holds every fiber it
/// can meet within some reach: for a ray leaving fiber i, i's neighbours; for a ray
/// entering along +x, the first two blocks of its strip (reach: where the third block
/// starts). The lanes' lists are tested in turn, each pair of slots' nearer a row; the
/// rows transposed, the nearest is a compare down the columns. A hit within the reach
/// is the answer, and so is none if the ray leaves the disc of all fibers within it;
/// the other lanes' rays are traced one at a time (nearest_one).
void nearest(const Fibers& f, I want, V ox, V oy, V dx, V dy, I exclude, V& best, I& id) {
    if (!f.lists) {
        nearest_all_lanes(f, ox, oy, dx, dy, exclude, best, id);
        return;
    }
    constexpr int K = neighbours;
    const float* nothing = f.neighbour_xyr2 + std::ptrdiff_t(f.count) * 3 * K;
    const std::int32_t* nothing_id = f.neighbour_id + std::ptrdiff_t(f.count) * K;
    const unsigned wanted = bits(want);
    V t[W], which[W], reach;
    for (int l = 0; l < W; ++l) {
        const float* n = nothing;
        const std::int32_t* ids = nothing_id;
        reach[l] = -inf;  // not settled here
        if ((wanted >> l & 1) == 0) {
        } else if (exclude[l] >= 0) {
            n = f.neighbour_xyr2 + std::ptrdiff_t(exclude[l]) * 3 * K;
            ids = f.neighbour_id + std::ptrdiff_t(exclude[l]) * K;
            reach[l] = f.reach[exclude[l]];
        } else if (dy[l] == 0 && dx[l] > 0) {
            const float v = (oy[l] - f.strip_y0) * f.strip_inv_h;
            reach[l] = inf;  // passes above or below every fiber
            if (v >= 0 && v < float(f.strips)) {
                const int k = int(v);
                const std::ptrdiff_t b0 = f.strip_begin[k];
                n = f.strip_xyr2 + b0 * 24;
                ids = f.strip_id + b0 * 8;
                reach[l] = f.strip_begin[k + 1] - b0 > 2
                               ? (f.strip_front[b0 + 2] - ox[l]) / dx[l]
                               : inf;
            }
        }
        const V lox = broadcast(ox, l), loy = broadcast(oy, l);
        const V ldx = broadcast(dx, l), ldy = broadcast(dy, l);
        const V a = entry(load(n), load(n + 8), load(n + 16), lox, loy, ldx, ldy);
        const V b = entry(load(n + 24), load(n + 32), load(n + 40), lox, loy, ldx, ldy);
        const I second = b < a;
        t[l] = second ? b : a;
        which[l] = V(second ? load_i(ids + 8) : load_i(ids));
    }
    transpose(t);
    transpose(which);
    best = t[0];
    I k = I(which[0]);
    for (int s = 1; s < W; ++s) {
        const I nearer = t[s] < best;
        best = nearer ? t[s] : best;
        k = nearer ? I(which[s]) : k;
    }
    const I within = best <= reach;
    const I found = want & within & (best < inf);
    const V od = ox * dx + oy * dy;
    const V out = vsqrt(vmax(od * od - (ox * ox + oy * oy) + f.bound2, splat(0))) - od;
    const I settled = found | (want & (within | (out <= reach)));
    best = found ? best : splat(inf);
    id = found ? k : splat_i(-1);
    for (unsigned b = bits(want & ~settled); b != 0; b &= b - 1) {
        const int l = __builtin_ctz(b);
        const Hit h = nearest_one(f, ox[l], oy[l], dx[l], dy[l], exclude[l]);
        best[l] = h.t;
        id[l] = h.id;
    }
}

/// Centre, radius and inverse radius of fiber id[l] in each lane (fiber 0 where none).
void fiber_of(const Fibers& f, I id, V& x, V& y, V& r, V& inv_r) {
    for (int l = 0; l < W; ++l) {
        const int k = id[l] < 0 ? 0 : id[l];
        x[l] = f.x[k], y[l] = f.y[k], r[l] = f.r[k], inv_r[l] = f.inv_r[k];
    }
}

/// A group of W lanes, each tracing one ray: its position, direction (dz along the
/// fibers, 0 in 2D), the normal where it stands and the fiber it is in (or last left)
/// with its radius and inverse, the path length inside, inside or not, the fiber to skip,
/// counters, its stream and its ray (-1: idle).
struct Lanes {
    V ox, oy, dx, dy, dz, nx, ny, fx, fy, fr, finv, length;
    I inside, exclude, events, chords, ray;
    U key_lo, key_hi, counter;
};

/// The rays of one kernel call: handed to lanes as they free up, each starting at x =
/// start travelling along (dx, 0, dz), and their paths (RayPath or RoughRayPath) written
/// as they end.
template <typename Path>
struct RayPool {
    const LaneRay* rays;
    std::size_t n;
    Path* out;
    float start, dx, dz;
    std::size_t next = 0;

    /// Lane l of \p g takes the next ray, or goes idle when none is left.
    void take(Lanes& g, int l) {
        if (next == n) {
            g.ray[l] = -1;
            return;
        }
        const LaneRay& r = rays[next];
        g.ox[l] = start, g.oy[l] = r.y, g.dx[l] = dx, g.dy[l] = 0, g.dz[l] = dz;
        g.length[l] = 0, g.inside[l] = 0, g.exclude[l] = -1, g.events[l] = 0;
        g.chords[l] = 0, g.key_lo[l] = r.key_lo, g.key_hi[l] = r.key_hi, g.counter[l] = 0;
        g.ray[l] = std::int32_t(next++);
    }

    /// The rays of the lanes \p done end (Scattered becomes Unscattered for a ray that
    /// met nothing); those lanes take the next rays.
    void finish(Lanes& g, I done, RayFate fate_if_scattered) {
        for (unsigned b = bits(done); b != 0; b &= b - 1) {
            const int l = __builtin_ctz(b);
            RayFate fate = fate_if_scattered;
            if (fate == RayFate::Scattered && g.events[l] == 0)
                fate = RayFate::Unscattered;
            if constexpr (std::is_same_v<Path, RoughRayPath>)
                out[g.ray[l]] = {fate,    g.dx[l],     g.dy[l],
                                 g.dz[l], g.length[l], g.chords[l]};
            else
                out[g.ray[l]] = {fate, g.dx[l], g.dy[l], g.length[l], g.chords[l]};
            take(g, l);
        }
    }

    /// Runs two groups of lanes until all rays have ended, each group alternating its
    /// \p outside and \p inside phases, the two groups half a round apart: each phase of
    /// one group is followed by one of the other's, which does not depend on it, so that
    /// their dependent chains (square roots, divisions) overlap in the out-of-order
    /// window. (Whole rounds of each group in turn were 9-14 % slower; a third group
    /// gains nothing.)
    template <typename Outside, typename Inside>
    void run(const Outside& outside, const Inside& inside) {
        Lanes a{}, b{};
        for (int l = 0; l < W; ++l) take(a, l);
        for (int l = 0; l < W; ++l) take(b, l);
        while (any((a.ray >= 0) | (b.ray >= 0))) {
            outside(a);
            inside(b);
            inside(a);
            outside(b);
        }
    }
};

}  // namespace
}  // namespace loom::sim2d::lanes
