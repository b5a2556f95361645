#pragma once

// What the lane tracer's kernels share (lane_kernel.h, rough_lane_kernel.h): 8-lane
// vectors (GCC vector extensions; AVX where the file is built for it), masks, the
// counter-based random numbers, Fresnel, the snap onto a circle and the nearest-fiber
// query. Only correctly rounded operations (no reciprocal estimates, whose bits differ
// between CPU makers), so a kernel computes the same bits on every CPU it runs on.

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

constexpr int W = 8;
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

/// Fresnel reflectance of a dielectric entered from outside (cos_i in (0, 1], eta > 1:
/// no total internal reflection), as fresnel_dielectric, with its two quotients over
/// one division.
V fresnel(V cos_i, float eta) {
    cos_i = cos_i > 1 ? splat(1) : cos_i;
    const V sin2_t = (1 - cos_i * cos_i) * (1 / (eta * eta));
    const V cos_t = vsqrt(vmax(1 - sin2_t, splat(0)));
    const V a = eta * cos_i - cos_t, b = eta * cos_i + cos_t;  // parallel: a / b
    const V c = cos_i - eta * cos_t, d = cos_i + eta * cos_t;  // perpendicular: c / d
    return (a * a * (d * d) + c * c * (b * b)) / (b * b * (d * d) * 2);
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

/// The nearest fiber ahead of each lane's ray (origin o, unit in-plane direction d),
/// skipping fiber \p exclude: its distance in \p best (infinite if none) and index in
/// \p id (-1 if none). Every fiber is tested in all lanes, in two accumulators (even
/// and odd fibers) so that two compare-and-select chains overlap; root = qd - sqrt(r^2 -
/// (q x d)^2) is the entry distance (q from the origin to the centre): NaN where the ray
/// misses, positive only for a fiber ahead with the origin outside it (qd^2 + (q x d)^2 =
/// |q|^2 > r^2), so one comparison stands for those three tests.
void nearest(const Fibers& f, V ox, V oy, V dx, V dy, I exclude, V& best, I& id) {
    const float inf = std::numeric_limits<float>::infinity();
    V best0 = splat(inf), best1 = splat(inf);
    I id0 = splat_i(-1), id1 = splat_i(-1);
    const auto test = [&](int j, I jv, V& b, I& k) {
        const V qx = f.x[j] - ox, qy = f.y[j] - oy;
        const V qd = qx * dx + qy * dy, cross = qx * dy - qy * dx;
        const V root = qd - vsqrt(f.r2[j] - cross * cross);
        const I ok = ~(exclude == jv) & (root > 0) & (root < b);
        b = ok ? root : b;
        k = ok ? jv : k;
    };
    int j = 0;
    I jv = splat_i(0);
    for (; j + 1 < f.count; j += 2, jv += 2) {
        test(j, jv, best0, id0);
        test(j + 1, jv + 1, best1, id1);
    }
    if (j < f.count) test(j, jv, best0, id0);
    // The nearer of the two; on a tie the lower fiber index, as one chain would.
    const I second = (best1 < best0) | ((best1 == best0) & (id1 < id0) & (id1 >= 0));
    best = second ? best1 : best0;
    id = second ? id1 : id0;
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

    /// Runs two groups of lanes in turn, one round of \p step each, until all rays have
    /// ended: their dependent chains (square roots, divisions) overlap in the
    /// out-of-order window, one group's where the other's wait (a third group gained
    /// nothing).
    template <typename Step>
    void run(const Step& step) {
        Lanes a{}, b{};
        for (int l = 0; l < W; ++l) take(a, l);
        for (int l = 0; l < W; ++l) take(b, l);
        for (bool more = true; more;) {
            const bool more_a = step(a);
            const bool more_b = step(b);
            more = more_a || more_b;
        }
    }
};

}  // namespace
}  // namespace loom::sim2d::lanes
