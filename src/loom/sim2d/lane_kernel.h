#pragma once

// The lane tracer's kernel (lane_tracer.h), included by lane_kernel_avx2.cpp (built
// with -mavx2 -mfma, products and sums fused) and lane_kernel_generic.cpp (the baseline
// ISA, no fusing) with LOOM_LANE_KERNEL naming the function.

#include "lane_simd.h"

namespace loom::sim2d::lanes {

void LOOM_LANE_KERNEL(const Scene& s, const LaneRay* rays, std::size_t n, RayPath* out) {
    const float k_in = 1 / s.eta_p;
    RayPool<RayPath> pool{rays, n, out, s.start, 1, 0};
    const I max_events = splat_i(s.max_interactions);
    // One round of every lane of a group: false once the group is idle.
    auto step = [&](Lanes& g) {
        auto& [ox, oy, dx, dy, dz, nx, ny, fx, fy, fr, finv, length, inside, exclude,
               events, chords, ray, key_lo, key_hi, counter] = g;
        const I active = ray >= 0;
        if (!any(active)) return false;

        // Outside: the nearest fiber ahead.
        const I outside = active & ~inside;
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
            pool.finish(g, lost, RayFate::Lost);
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

    pool.run(step);
}

}  // namespace loom::sim2d::lanes
