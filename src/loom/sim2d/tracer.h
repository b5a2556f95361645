#pragma once

#include <loom/core/rng.h>
#include <loom/sim2d/circle_grid.h>

namespace loom::sim2d {

/// \brief The optics of one 2D trace: fiber index eta and longitudinal incidence angle
/// theta_i, reduced to the cross-section plane (the paper's supplement, sec. 2;
/// docs/conventions.md).
///
/// In-plane refraction uses the Bravais index eta' = sqrt(eta^2 - sin^2 theta) / cos
/// theta; Fresnel uses the real eta at the true 3D incidence angle, cos = cos(theta_i)
/// cos(gamma) for an in-plane angle gamma from the normal; a 2D path length l is l /
/// cos(theta_t) in 3D, sin(theta_t) = sin(theta_i) / eta. At theta_i = 0 all reduce to
/// the plain 2D trace.
struct Optics {
    Optics(double eta, double theta_i_radians);

    float eta;              ///< real index, for Fresnel
    float eta_p;            ///< Bravais index, for in-plane refraction
    float cos_theta;        ///< cos(theta_i)
    float inv_cos_theta_t;  ///< 3D path length per unit 2D length inside a fiber
};

/// How a traced ray ended.
enum class RayFate : std::uint8_t {
    Scattered,    ///< left the thread after at least one interaction
    Unscattered,  ///< crossed the thread without touching a fiber
    Lost,  ///< stopped by the interaction cap (e.g. trapped by internal reflection)
};

struct RayPath {
    RayFate fate;
    float dx, dy;  ///< final direction (exit direction if Scattered)
    float length;  ///< total 2D path length inside fibers
    int chords;    ///< chords traversed inside fibers (the lobe p of a single circle)
};

/// \brief Traces one ray that enters travelling along +x at height \p y in [-R, R]: at
/// every fiber interface it reflects with the Fresnel probability and refracts otherwise;
/// inside a fiber the path to the next interface is the analytic chord.
///
/// \param max_interactions Interface events after which the ray counts as Lost.
RayPath trace_ray(const CircleGrid& grid, const Optics& optics, float y, Rng& rng,
                  int max_interactions);

}  // namespace loom::sim2d
