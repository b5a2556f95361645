#pragma once

// The lane tracer's 3D kernel through rough fibers (LaneTracer::trace_rough: the
// trace_rough_ray of rough_tracer.h, one ray per lane), included by
// lane_kernel_avx2.cpp and lane_kernel_generic.cpp with LOOM_ROUGH_KERNEL naming it.

#include <numbers>

#include "lane_simd.h"

namespace loom::sim2d::lanes {
namespace {

/// sin x for x in [-pi, pi]: folded into [-pi/2, pi/2], then its Taylor polynomial to
/// x^11 (error under 6e-8).
V sin_pi(V x) {
    constexpr float half_pi = std::numbers::pi_v<float> / 2,
                    pi = std::numbers::pi_v<float>;
    x = x > half_pi ? pi - x : (x < -half_pi ? -pi - x : x);
    const V x2 = x * x;
    return x
           * (1
              + x2
                    * (-1.f / 6
                       + x2
                             * (1.f / 120
                                + x2
                                      * (-1.f / 5040
                                         + x2
                                               * (1.f / 362880
                                                  + x2 * (-1.f / 39916800))))));
}

/// sin and cos of phi in [0, 2 pi).
void sincos_2pi(V phi, V& s, V& c) {
    constexpr float pi = std::numbers::pi_v<float>;
    const V x = phi - pi;  // sin phi = -sin x, cos phi = -cos x = -sin(x + pi / 2)
    s = -sin_pi(x);
    const V y = x + pi / 2;
    c = -sin_pi(y > pi ? y - 2 * pi : y);
}

/// Fresnel reflectance for a cosine of either sign to a surface of relative index eta
/// (fresnel_dielectric): 1 beyond the critical angle.
V fresnel_any(V cos_i, V eta) {
    cos_i = cos_i > 1 ? splat(1) : (cos_i < -1 ? splat(-1) : cos_i);
    const I flip = cos_i < 0;
    eta = flip ? 1 / eta : eta;
    cos_i = flip ? -cos_i : cos_i;
    const V sin2_t = (1 - cos_i * cos_i) / (eta * eta);
    const V cos_t = vsqrt(vmax(1 - sin2_t, splat(0)));
    const V a = eta * cos_i - cos_t, b = eta * cos_i + cos_t;
    const V c = cos_i - eta * cos_t, d = cos_i + eta * cos_t;
    const V f = (a * a * (d * d) + c * c * (b * b)) / (b * b * (d * d) * 2);
    return sin2_t >= 1 ? splat(1) : f;
}

/// 3D unit vector in lanes.
struct V3 {
    V x, y, z;
};
V dot(const V3& a, const V3& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
V3 normalized(const V3& a) {
    const V inv = 1 / vsqrt(dot(a, a));
    return {a.x * inv, a.y * inv, a.z * inv};
}

}  // namespace

void LOOM_ROUGH_KERNEL(const RoughScene& s, const LaneRay* rays, std::size_t n,
                       RoughRayPath* out) {
    const float alpha = s.alpha;
    RayPool<RoughRayPath> pool{rays, n, out, s.start, s.cos_theta, -s.sin_theta};
    const I max_events = splat_i(s.max_interactions);

    // One interface event in the lanes of \p go: direction d at a surface whose macro
    // normal (mx, my, 0) faces the incoming side, k the incident over the transmitted
    // index; a visible GGX normal is drawn, and drawn again (at most 8 times, then the
    // macro normal) while the event would leave on the wrong side. Returns the lanes
    // that crossed.
    auto interact = [&](Lanes& g, I go, V mx, V my, float k) {
        const V3 wi{-g.dx, -g.dy, -g.dz};
        // Local frame: z the macro normal, x the fiber axis, y = n x axis = (my, -mx, 0).
        const V wlx = wi.z, wly = wi.x * my - wi.y * mx, wlz = wi.x * mx + wi.y * my;
        V3 ws{alpha * wlx, alpha * wly, wlz};
        ws = normalized(ws);
        I pending = go, crossed = splat_i(0);
        V3 result{g.dx, g.dy, g.dz};
        for (int attempt = 0; any(pending); ++attempt) {
            V3 m{mx, my, splat(0)};
            const I rough =
                pending & (wlz > 0) & splat_i(alpha > 0 && attempt < 8 ? -1 : 0);
            if (any(rough)) {
                const V u1 = uniform(g.key_lo, g.key_hi, g.counter);
                const V u2 = uniform(g.key_lo, g.key_hi, g.counter + 1);
                g.counter = rough ? g.counter + 2 : g.counter;
                V sp, cp;
                sincos_2pi(2 * std::numbers::pi_v<float> * u1, sp, cp);
                const V z = (1 - u2) * (1 + ws.z) - ws.z;
                const V sin_t = vsqrt(vmax(1 - z * z, splat(0)));
                const V3 h{sin_t * cp + ws.x, sin_t * sp + ws.y, z + ws.z};
                const V3 ml = normalized({alpha * h.x, alpha * h.y, vmax(h.z, splat(0))});
                // m = axis * ml.x + y * ml.y + n * ml.z
                const V3 rm{my * ml.y + mx * ml.z, -mx * ml.y + my * ml.z, ml.x};
                m = {rough ? rm.x : m.x, rough ? rm.y : m.y, rough ? rm.z : m.z};
            }
            const V c = dot(wi, m);
            const V f = fresnel_any(c, splat(1 / k));
            const V u3 = uniform(g.key_lo, g.key_hi, g.counter);
            g.counter = pending ? g.counter + 1 : g.counter;
            const I cross = ~(u3 < f);
            const V cos_t = vsqrt(vmax(1 - k * k * (1 - c * c), splat(0)));
            const V a = k * c - cos_t;
            const V3 refl{m.x * (2 * c) - wi.x, m.y * (2 * c) - wi.y,
                          m.z * (2 * c) - wi.z};
            const V3 refr{g.dx * k + m.x * a, g.dy * k + m.y * a, g.dz * k + m.z * a};
            const V3 o{cross ? refr.x : refl.x, cross ? refr.y : refl.y,
                       cross ? refr.z : refl.z};
            // Reflections stay on the incoming side, refractions cross it; the macro
            // normal is always consistent.
            const V side = o.x * mx + o.y * my;
            const I done = pending & ((cross ? side < 0 : side > 0) | ~rough);
            const V3 d = normalized(o);
            result = {done ? d.x : result.x, done ? d.y : result.y,
                      done ? d.z : result.z};
            crossed = done ? cross : crossed;
            pending = pending & ~done;
        }
        g.dx = go ? result.x : g.dx, g.dy = go ? result.y : g.dy;
        g.dz = go ? result.z : g.dz;
        return go & crossed;
    };

    // Outside: the nearest fiber along the in-plane part of the direction.
    auto outside_phase = [&](Lanes& g) {
        const I outside = (g.ray >= 0) & ~g.inside;
        if (any(outside)) {
            const V plane = vsqrt(g.dx * g.dx + g.dy * g.dy);
            const I along =
                outside & (plane < 1e-7f);  // travels along the fibers: leaves
            pool.finish(g, along, RayFate::Scattered);
            const I query = outside & ~along;
            const V inv_plane = 1 / vmax(plane, splat(1e-7f));
            const V ux = g.dx * inv_plane, uy = g.dy * inv_plane;
            V best, bx, by, br, binv;
            I id;
            nearest(s.fibers, query, g.ox, g.oy, ux, uy, g.exclude, best, id);
            fiber_of(s.fibers, id, bx, by, br, binv);
            const I hit = query & (id >= 0);
            pool.finish(g, query & ~hit, RayFate::Scattered);
            g.events = hit ? g.events + 1 : g.events;
            const I lost = hit & (g.events > max_events);
            pool.finish(g, lost, RayFate::Lost);
            const I go = hit & ~lost;
            if (any(go)) {
                V px = g.ox + best * ux, py = g.oy + best * uy, mx, my;
                snap(bx, by, br, binv, px, py, mx, my);
                g.ox = go ? px : g.ox, g.oy = go ? py : g.oy;
                g.nx = go ? mx : g.nx, g.ny = go ? my : g.ny;
                g.fx = go ? bx : g.fx, g.fy = go ? by : g.fy, g.fr = go ? br : g.fr;
                g.finv = go ? binv : g.finv;
                g.exclude = go ? id : g.exclude;
                const I enter = interact(g, go, g.nx, g.ny, 1 / s.eta);
                g.inside = enter ? splat_i(-1) : g.inside;
            }
        }
    };

    // Inside: chords to the far wall until the ray refracts out.
    auto inside_phase = [&](Lanes& g) {
        const I in = (g.ray >= 0) & g.inside;
        if (any(in)) {
            const V plane = vsqrt(g.dx * g.dx + g.dy * g.dy);
            const I along = in & (plane < 1e-7f);  // along the fiber: lost
            pool.finish(g, along, RayFate::Lost);
            const I chord = in & ~along;
            const V inv_plane = 1 / vmax(plane, splat(1e-7f));
            const V ux = g.dx * inv_plane, uy = g.dy * inv_plane;
            const V t = -2 * g.fr * (ux * g.nx + uy * g.ny);
            V px = g.ox + t * ux, py = g.oy + t * uy, mx, my;
            snap(g.fx, g.fy, g.fr, g.finv, px, py, mx, my);
            g.length = chord ? g.length + t * inv_plane : g.length;
            g.chords = chord ? g.chords + 1 : g.chords;
            g.events = chord ? g.events + 1 : g.events;
            const I lost = chord & (g.events > max_events);
            pool.finish(g, lost, RayFate::Lost);
            const I go = chord & ~lost;
            g.ox = go ? px : g.ox, g.oy = go ? py : g.oy;
            g.nx = go ? mx : g.nx, g.ny = go ? my : g.ny;
            const I leave = interact(g, go, -g.nx, -g.ny, s.eta);
            g.inside = leave ? splat_i(0) : g.inside;
        }
    };

    pool.run(outside_phase, inside_phase);
}

}  // namespace loom::sim2d::lanes
