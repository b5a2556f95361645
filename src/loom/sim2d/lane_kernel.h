#pragma once

// The lane tracer's kernel (lane_tracer.h), included by lane_kernel_avx2.cpp (built
// with -mavx2) and lane_kernel_generic.cpp (the baseline ISA) with LOOM_LANE_KERNEL
// naming the function. Both are built with -ffp-contract=off and use only correctly
// rounded operations (no reciprocal estimates), so they compute the same bits.

#include <cstdint>
#include <limits>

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

}  // namespace

void LOOM_LANE_KERNEL(const Scene& s, const LaneRay* rays, std::size_t n, RayPath* out) {
    const float inf = std::numeric_limits<float>::infinity();
    const float k_in = 1 / s.eta_p;
    // Lane state: position, direction, the normal where it stands and the fiber it is
    // in (or last left) with its radius and inverse, the path length inside, inside or
    // not, the fiber to skip, counters, its stream and its ray (-1: idle).
    struct Lanes {
        V ox, oy, dx, dy, nx, ny, fx, fy, fr, finv, length;
        I inside, exclude, events, chords, ray;
        U key_lo, key_hi, counter;
    };
    std::size_t next = 0;
    auto start = [&](Lanes& g, int l) {
        if (next == n) {
            g.ray[l] = -1;
            return;
        }
        const LaneRay& r = rays[next];
        g.ox[l] = s.start, g.oy[l] = r.y, g.dx[l] = 1, g.dy[l] = 0, g.length[l] = 0;
        g.inside[l] = 0, g.exclude[l] = -1, g.events[l] = 0, g.chords[l] = 0;
        g.key_lo[l] = r.key_lo, g.key_hi[l] = r.key_hi, g.counter[l] = 0;
        g.ray[l] = std::int32_t(next++);
    };
    auto finish = [&](Lanes& g, I done, RayFate fate_if_scattered) {
        for (unsigned b = bits(done); b != 0; b &= b - 1) {
            const int l = __builtin_ctz(b);
            RayFate fate = fate_if_scattered;
            if (fate == RayFate::Scattered && g.events[l] == 0)
                fate = RayFate::Unscattered;
            out[g.ray[l]] = {fate, g.dx[l], g.dy[l], g.length[l], g.chords[l]};
            start(g, l);
        }
    };
    auto fill = [&](Lanes& g) {
        g = Lanes{};
        for (int l = 0; l < W; ++l) start(g, l);
    };

    const I max_events = splat_i(s.max_interactions);
    // One round of every lane of a group: false once the group is idle.
    auto step = [&](Lanes& g) {
        auto& [ox, oy, dx, dy, nx, ny, fx, fy, fr, finv, length, inside, exclude, events,
               chords, ray, key_lo, key_hi, counter] = g;
        const I active = ray >= 0;
        if (!any(active)) return false;

        // Outside: the nearest fiber ahead, every fiber tested in all lanes.
        const I outside = active & ~inside;
        if (any(outside)) {
            // Only the nearest distance and its fiber are carried through the loop (the
            // fiber's centre and radius are looked up after it), in two accumulators,
            // even and odd fibers, so that two compare-and-select chains overlap.
            V best0 = splat(inf), best1 = splat(inf);
            I id0 = splat_i(-1), id1 = splat_i(-1);
            const auto test = [&](int j, V& best, I& id) {
                const V qx = s.x[j] - ox, qy = s.y[j] - oy;
                const V qd = qx * dx + qy * dy;
                const V c = qx * qx + qy * qy - s.r2[j];
                const V disc = qd * qd - c;
                const V root = qd - vsqrt(vmax(disc, splat(0)));
                const I ok =
                    (disc >= 0) & (qd > 0) & (c >= 0) & (exclude != j) & (root < best);
                best = ok ? root : best;
                id = ok ? splat_i(j) : id;
            };
            int j = 0;
            for (; j + 1 < s.fibers; j += 2) {
                test(j, best0, id0);
                test(j + 1, best1, id1);
            }
            if (j < s.fibers) test(j, best0, id0);
            // The nearer of the two; on a tie the lower fiber index, as one chain would.
            const I second =
                (best1 < best0) | ((best1 == best0) & (id1 < id0) & (id1 >= 0));
            const V best = second ? best1 : best0;
            const I id = second ? id1 : id0;
            V bx, by, br, binv;
            for (int l = 0; l < W; ++l) {
                const int f = id[l] < 0 ? 0 : id[l];
                bx[l] = s.x[f], by[l] = s.y[f], br[l] = s.r[f], binv[l] = s.inv_r[f];
            }
            const I hit = outside & (id >= 0);
            finish(g, outside & ~hit,
                   RayFate::Scattered);  // left the thread (or missed it)
            events = hit ? events + 1 : events;
            const I lost = hit & (events > max_events);
            finish(g, lost, RayFate::Lost);
            const I go = hit & ~lost;
            if (any(go)) {
                V px = ox + best * dx, py = oy + best * dy, mx, my;
                snap(bx, by, br, binv, px, py, mx, my);
                ox = go ? px : ox, oy = go ? py : oy, nx = go ? mx : nx,
                ny = go ? my : ny;
                fx = go ? bx : fx, fy = go ? by : fy, fr = go ? br : fr;
                finv = go ? binv : finv;
                exclude = go ? id : exclude;
                const V cos_i = -(dx * nx + dy * ny);
                const V u = uniform(key_lo, key_hi, counter);
                counter = go ? counter + 1 : counter;
                const I reflect = go & (u < fresnel(s.cos_theta * cos_i, s.eta));
                const I enter = go & ~reflect;
                const V cos_t =
                    vsqrt(vmax(1 - k_in * k_in * (1 - cos_i * cos_i), splat(0)));
                const V a = k_in * cos_i - cos_t;
                const V rdx = dx + 2 * cos_i * nx, rdy = dy + 2 * cos_i * ny;
                const V tdx = k_in * dx + a * nx, tdy = k_in * dy + a * ny;
                dx = reflect ? rdx : (enter ? tdx : dx);
                dy = reflect ? rdy : (enter ? tdy : dy);
                inside = enter ? splat_i(-1) : inside;
            }
        }

        // Inside: the chord to the far wall, then reflection (Fresnel or total internal
        // reflection) or refraction out.
        const I in = (ray >= 0) & inside;
        if (any(in)) {
            const V t = -2 * fr * (dx * nx + dy * ny);
            V px = ox + t * dx, py = oy + t * dy, mx, my;
            snap(fx, fy, fr, finv, px, py, mx, my);
            length = in ? length + t : length;
            chords = in ? chords + 1 : chords;
            events = in ? events + 1 : events;
            const I lost = in & (events > max_events);
            finish(g, lost, RayFate::Lost);
            const I go = in & ~lost;
            ox = go ? px : ox, oy = go ? py : oy, nx = go ? mx : nx, ny = go ? my : ny;
            const V cos_in = dx * nx + dy * ny;
            const V sin_out = s.eta_p * vsqrt(vmax(1 - cos_in * cos_in, splat(0)));
            const V cos_out = vsqrt(vmax(1 - sin_out * sin_out, splat(0)));
            const V f = sin_out < 1 ? fresnel(s.cos_theta * cos_out, s.eta) : splat(1);
            const V u = uniform(key_lo, key_hi, counter);
            counter = go ? counter + 1 : counter;
            const I reflect = go & (u < f);
            const I leave = go & ~reflect;
            const V cos_t =
                vsqrt(vmax(1 - s.eta_p * s.eta_p * (1 - cos_in * cos_in), splat(0)));
            const V a = s.eta_p * cos_in - cos_t;
            const V rdx = dx - 2 * cos_in * nx, rdy = dy - 2 * cos_in * ny;
            const V tdx = s.eta_p * dx - a * nx, tdy = s.eta_p * dy - a * ny;
            dx = reflect ? rdx : (leave ? tdx : dx);
            dy = reflect ? rdy : (leave ? tdy : dy);
            inside = leave ? splat_i(0) : inside;
        }
        return true;
    };

    // Two groups of lanes in turn: their dependent chains (square roots, divisions)
    // overlap in the out-of-order window, one group's where the other's wait.
    Lanes a, b;
    fill(a);
    fill(b);
    for (bool more = true; more;) {
        const bool more_a = step(a);
        const bool more_b = step(b);
        more = more_a || more_b;
    }
}

}  // namespace loom::sim2d::lanes
