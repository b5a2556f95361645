#pragma once

// The lane tracer's kernel (lane_tracer.h), included by lane_kernel_avx2.cpp (built
// with -mavx2 -mfma, products and sums fused) and lane_kernel_generic.cpp (the baseline
// ISA, no fusing) with LOOM_LANE_KERNEL naming the function.

#include "lane_simd.h"

namespace loom::sim2d::lanes {

void LOOM_LANE_KERNEL(const Scene& s, const LaneRay* rays, std::size_t n, RayPath* out) {
    const float k_in = 1 / s.eta_p;
    const float kappa = bravais_cosine_scale(s.cos_theta, s.eta_p, s.eta);
    RayPool<RayPath> pool{rays, n, out, s.start, 1, 0};
    const I max_events = splat_i(s.max_interactions);
    // Outside: the nearest fiber ahead.
    auto outside_phase = [&](Lanes& g) {
        auto& [ox, oy, dx, dy, dz, nx, ny, fx, fy, fr, finv, length, inside, exclude,
               events, chords, ray, key_lo, key_hi, counter] = g;
        const I outside = (ray >= 0) & ~inside;
        if (any(outside)) {
            V best, bx, by, br, binv;
            I id;
            nearest(s.fibers, outside, ox, oy, dx, dy, exclude, best, id);
            fiber_of(s.fibers, id, bx, by, br, binv);
            const I hit = outside & (id >= 0);
            pool.finish(g, outside & ~hit,
                        RayFate::Scattered);  // left the thread (or missed it)
            events = hit ? events + 1 : events;
            const I lost = hit & (events > max_events);
            pool.finish(g, lost, RayFate::Lost);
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
                const V cos_t =
                    vsqrt(vmax(1 - k_in * k_in * (1 - cos_i * cos_i), splat(0)));
                const V u = uniform(key_lo, key_hi, counter);
                counter = go ? counter + 1 : counter;
                const I reflect =
                    go & fresnel_reflects(u, s.cos_theta * cos_i, kappa * cos_t, s.eta);
                const I enter = go & ~reflect;
                const V a = k_in * cos_i - cos_t;
                const V rdx = dx + 2 * cos_i * nx, rdy = dy + 2 * cos_i * ny;
                const V tdx = k_in * dx + a * nx, tdy = k_in * dy + a * ny;
                dx = reflect ? rdx : (enter ? tdx : dx);
                dy = reflect ? rdy : (enter ? tdy : dy);
                inside = enter ? splat_i(-1) : inside;
            }
        }
    };

    // Inside: the chord to the far wall, then reflection (Fresnel or total internal
    // reflection) or refraction out.
    auto inside_phase = [&](Lanes& g) {
        auto& [ox, oy, dx, dy, dz, nx, ny, fx, fy, fr, finv, length, inside, exclude,
               events, chords, ray, key_lo, key_hi, counter] = g;
        const I in = (ray >= 0) & inside;
        if (any(in)) {
            const V t = -2 * fr * (dx * nx + dy * ny);
            V px = ox + t * dx, py = oy + t * dy, mx, my;
            snap(fx, fy, fr, finv, px, py, mx, my);
            length = in ? length + t : length;
            chords = in ? chords + 1 : chords;
            events = in ? events + 1 : events;
            const I lost = in & (events > max_events);
            pool.finish(g, lost, RayFate::Lost);
            const I go = in & ~lost;
            ox = go ? px : ox, oy = go ? py : oy, nx = go ? mx : nx, ny = go ? my : ny;
            const V cos_in = dx * nx + dy * ny;
            // The outer cosine of the way out: none (total internal reflection) where
            // the radicand is not positive.
            const V radicand = 1 - s.eta_p * s.eta_p * (1 - cos_in * cos_in);
            const V cos_t = vsqrt(vmax(radicand, splat(0)));
            const V u = uniform(key_lo, key_hi, counter);
            counter = go ? counter + 1 : counter;
            const I reflect =
                go
                & ((radicand <= 0)
                   | fresnel_reflects(u, s.cos_theta * cos_t, kappa * cos_in, s.eta));
            const I leave = go & ~reflect;
            const V a = s.eta_p * cos_in - cos_t;
            const V rdx = dx - 2 * cos_in * nx, rdy = dy - 2 * cos_in * ny;
            const V tdx = s.eta_p * dx - a * nx, tdy = s.eta_p * dy - a * ny;
            dx = reflect ? rdx : (leave ? tdx : dx);
            dy = reflect ? rdy : (leave ? tdy : dy);
            inside = leave ? splat_i(0) : inside;
        }
    };

    pool.run(outside_phase, inside_phase);
}

}  // namespace loom::sim2d::lanes
