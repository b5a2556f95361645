#include <cmath>

#include <loom/math/fresnel.h>
#include <loom/sim2d/tracer.h>

namespace loom::sim2d {

Optics::Optics(double eta_, double theta_i) {
    double sin_t = std::sin(theta_i), cos_t = std::cos(theta_i);
    eta = float(eta_);
    eta_p = float(std::sqrt(eta_ * eta_ - sin_t * sin_t) / cos_t);
    cos_theta = float(cos_t);
    inv_cos_theta_t = float(1 / std::sqrt(1 - sin_t * sin_t / (eta_ * eta_)));
}

namespace {

/// Refracts unit d through a surface with unit normal (mx, my) facing the incoming side,
/// cos_i = -d.m, index ratio k = n_incident / n_transmitted; no total internal
/// reflection.
inline void refract(float& dx, float& dy, float mx, float my, float cos_i, float k) {
    float cos_t = std::sqrt(std::max(0.0f, 1 - k * k * (1 - cos_i * cos_i)));
    float a = k * cos_i - cos_t;
    dx = k * dx + a * mx;
    dy = k * dy + a * my;
}

}  // namespace

RayPath trace_ray(const CircleGrid& grid, const Optics& optics, float y, Rng& rng,
                  int max_interactions) {
    const auto& fibers = grid.fibers();
    // Start well outside the thread: no fiber is near the origin.
    float ox = -2 * grid.extent(), oy = y, dx = 1, dy = 0;
    float length = 0;
    int exclude = -1, interactions = 0, chords = 0;
    for (;;) {
        CircleGrid::Hit hit = grid.intersect(ox, oy, dx, dy, exclude);
        if (hit.fiber < 0)
            return {interactions == 0 ? RayFate::Unscattered : RayFate::Scattered, dx, dy,
                    length, chords};
        if (++interactions > max_interactions)
            return {RayFate::Lost, dx, dy, length, chords};

        const CircleGrid::Fiber& f = fibers[std::size_t(hit.fiber)];
        float px = ox + hit.t * dx, py = oy + hit.t * dy, nx, ny;
        snap_to_circle(f, px, py, nx, ny);
        float cos_i = -(dx * nx + dy * ny);
        float fr = fresnel_dielectric(optics.cos_theta * cos_i, optics.eta);
        if (rng.uniform_float() < fr) {
            // Reflection off the outside.
            dx += 2 * cos_i * nx;
            dy += 2 * cos_i * ny;
        } else {
            refract(dx, dy, nx, ny, cos_i, 1 / optics.eta_p);
            // Inside: chord to the far wall, then reflect (Fresnel or total internal
            // reflection) or refract out.
            for (;;) {
                float t = -2 * f.r * (dx * nx + dy * ny);
                length += t;
                ++chords;
                px += t * dx;
                py += t * dy;
                snap_to_circle(f, px, py, nx, ny);
                if (++interactions > max_interactions)
                    return {RayFate::Lost, dx, dy, length, chords};
                float cos_in = dx * nx + dy * ny;
                float sin_out =
                    optics.eta_p * std::sqrt(std::max(0.0f, 1 - cos_in * cos_in));
                bool reflect = true;
                if (sin_out < 1) {
                    float cos_out = std::sqrt(1 - sin_out * sin_out);
                    reflect = rng.uniform_float() < fresnel_dielectric(
                                  optics.cos_theta * cos_out, optics.eta);
                }
                if (!reflect) {
                    refract(dx, dy, -nx, -ny, cos_in, optics.eta_p);
                    break;
                }
                dx -= 2 * cos_in * nx;
                dy -= 2 * cos_in * ny;
            }
        }
        ox = px;
        oy = py;
        exclude = hit.fiber;
    }
}

}  // namespace loom::sim2d
