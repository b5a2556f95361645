#pragma once

#include <loom/core/rng.h>
#include <loom/sim2d/circle_grid.h>
#include <loom/sim2d/tracer.h>

namespace loom::sim2d {

/// The optics of one 3D trace through rough fibers (supplement sec. 2).
struct RoughOptics {
    RoughOptics(double eta, double theta_i_radians, double roughness);

    float eta;        ///< fiber index
    float alpha;      ///< GGX roughness of every fiber surface (0: smooth)
    float sin_theta;  ///< of the incident direction towards the light, theta_i
    float cos_theta;
};

/// How a 3D ray ended: fate, unit direction of travel (z along the fibers) and the 3D
/// length travelled inside fibers.
struct RoughRayPath {
    RayFate fate;
    float dx, dy, dz;
    float length;
    int chords;
};

/// \brief Traces one ray through a thread of rough fibers in 3D. It enters at height
/// \p y travelling along +x in the cross-section and with longitudinal component
/// -sin(theta_i) (so that the light lies at theta_i and the specular cone at
/// theta_o = -theta_i).
///
/// The fibers are parallel cylinders along z, so intersections are found in the
/// cross-section (CircleGrid) and 2D lengths become 3D ones through the in-plane part of
/// the direction. At each interface a microfacet normal is drawn from the GGX normals
/// visible from the incoming direction (Dupuy & Benyoub 2023) and the ray reflects with
/// the Fresnel probability at that normal, else refracts, in 3D with the real index.
/// With smooth surfaces that is exactly the Bravais-index reduction of sim2d's tracer:
/// the in-plane part of 3D refraction obeys eta' = sqrt(eta^2 - sin^2 theta) / cos theta.
/// A sampled event that would leave on the wrong side of the macro surface (a reflection
/// into it, a refraction back out) is drawn again, at most 8 times, then taken at the
/// macro normal: a single-scattering stand-in for the microsurface's multiple scattering
/// that neither loses nor creates energy.
RoughRayPath trace_rough_ray(const CircleGrid& grid, const RoughOptics& optics, float y,
                             Rng& rng, int max_interactions);

}  // namespace loom::sim2d
