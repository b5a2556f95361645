#include <cmath>

#include <loom/math/fresnel.h>
#include <loom/math/microfacet.h>
#include <loom/sim2d/rough_tracer.h>

namespace loom::sim2d {

RoughOptics::RoughOptics(double eta_, double theta_i, double roughness)
    : eta(float(eta_)),
      alpha(float(roughness)),
      sin_theta(float(std::sin(theta_i))),
      cos_theta(float(std::cos(theta_i))) {}

namespace {

using V = Vec3<float>;

/// \brief One interface event for direction of travel \p d at a surface whose macro
/// normal \p n (in the cross-section plane) faces the incoming side; \p k = incident over
/// transmitted index. Returns true if the ray crossed the interface; d becomes the new
/// direction.
bool interact(V& d, const V& n, float k, const GgxDistribution<float>& ggx, Rng& rng) {
    const V wi = -d;
    // Local frame: z = macro normal, x = the fiber axis (perpendicular to an in-plane n).
    const V x(0, 0, 1), y = cross(n, x);
    const V wl(dot(wi, x), dot(wi, y), dot(wi, n));
    for (int attempt = 0;; ++attempt) {
        V m = n;
        if (ggx.alpha() > 0 && attempt < 8 && wl.z > 0) {
            V ml = ggx.sample_visible(wl, rng.uniform_float(), rng.uniform_float());
            m = x * ml.x + y * ml.y + n * ml.z;
        }
        float c = dot(wi, m);
        float fr = fresnel_dielectric(c, 1 / k);
        V out;
        bool crossed = rng.uniform_float() >= fr;
        if (!crossed) {
            out = m * (2 * c) - wi;
        } else {
            float cos_t = std::sqrt(std::max(0.0f, 1 - k * k * (1 - c * c)));
            out = d * k + m * (k * c - cos_t);
        }
        // Macro-surface consistency: reflections stay on the incoming side, refractions
        // cross it. The macro normal itself is always consistent.
        float side = dot(out, n);
        if ((crossed ? side < 0 : side > 0) || m == n) {
            d = normalize(out);
            return crossed;
        }
    }
}

}  // namespace

RoughRayPath trace_rough_ray(const CircleGrid& grid, const RoughOptics& optics, float y,
                             Rng& rng, int max_interactions) {
    const auto& fibers = grid.fibers();
    const GgxDistribution<float> ggx(optics.alpha);
    float ox = -2 * grid.extent(), oy = y;
    V d(optics.cos_theta, 0, -optics.sin_theta);
    float length = 0;
    int exclude = -1, interactions = 0, chords = 0;
    auto end = [&](RayFate fate) {
        return RoughRayPath{fate, d.x, d.y, d.z, length, chords};
    };
    for (;;) {
        float in_plane = std::sqrt(d.x * d.x + d.y * d.y);
        if (in_plane < 1e-7f)
            return end(interactions == 0 ? RayFate::Unscattered : RayFate::Scattered);
        CircleGrid::Hit hit =
            grid.intersect(ox, oy, d.x / in_plane, d.y / in_plane, exclude);
        if (hit.fiber < 0)
            return end(interactions == 0 ? RayFate::Unscattered : RayFate::Scattered);
        if (++interactions > max_interactions) return end(RayFate::Lost);

        const CircleGrid::Fiber& f = fibers[std::size_t(hit.fiber)];
        float px = ox + hit.t * d.x / in_plane, py = oy + hit.t * d.y / in_plane, nx, ny;
        snap_to_circle(f, px, py, nx, ny);
        if (interact(d, V(nx, ny, 0), 1 / optics.eta, ggx, rng)) {
            // Inside: chords to the far wall until the ray refracts out.
            for (;;) {
                in_plane = std::sqrt(d.x * d.x + d.y * d.y);
                if (in_plane < 1e-7f) return end(RayFate::Lost);  // along the fiber
                float ux = d.x / in_plane, uy = d.y / in_plane;
                float t = -2 * f.r * (ux * nx + uy * ny);
                length += t / in_plane;
                ++chords;
                px += t * ux;
                py += t * uy;
                snap_to_circle(f, px, py, nx, ny);
                if (++interactions > max_interactions) return end(RayFate::Lost);
                if (interact(d, V(-nx, -ny, 0), optics.eta, ggx, rng)) break;
            }
        }
        ox = px;
        oy = py;
        exclude = hit.fiber;
    }
}

}  // namespace loom::sim2d
