#pragma once

#include <optional>

#include <loom/math/microfacet.h>
#include <loom/math/spectrum.h>
#include <loom/math/vec.h>

namespace loom::render {

/// \brief A direction drawn from a BSDF, in the local shading frame (z = normal).
/// \c weight is f |cos theta_i| / pdf; \c delta marks a specular (Dirac) lobe, whose pdf
/// is not a density and which light sampling cannot reach.
struct SurfaceSample {
    Vec3f wi;
    RGB weight;
    float pdf = 0;
    bool delta = false;
};

// Surface BSDFs in the local shading frame (z the normal on the side of wo), all
// two-sided: the caller flips the frame so that wo.z >= 0. eval() returns f |cos
// theta_i|.

/// Lambertian reflection (Mitsuba's `diffuse`): f = reflectance / pi.
struct Diffuse {
    RGB reflectance{0.5f};
    RGB eval(const Vec3f& wo, const Vec3f& wi) const;
    float pdf(const Vec3f& wo, const Vec3f& wi) const;
    std::optional<SurfaceSample> sample(const Vec3f& wo, float uc, Point2f u) const;
};

/// \brief A smooth dielectric interface (Mitsuba's `dielectric`): Fresnel reflection and
/// refraction, radiance scaled by 1/eta^2 on refraction. \c eta = interior / exterior
/// index; wo.z < 0 means wo is inside.
struct Dielectric {
    float eta = 1.5046f;
    std::optional<SurfaceSample> sample(const Vec3f& wo, float uc, Point2f u) const;
};

/// \brief A conductor (Mitsuba's `conductor` and `roughconductor`): the exact Fresnel
/// reflectance of complex index eta + i k per channel times \c specular; a mirror when
/// \c alpha = 0, else isotropic GGX of roughness alpha with separable Smith masking and
/// visible-normal sampling. eta = 0, k = 1 (Mitsuba's material "none") reflects all.
struct Conductor {
    RGB eta{0.0f}, k{1.0f}, specular{1.0f};
    float alpha = 0;
    RGB eval(const Vec3f& wo, const Vec3f& wi) const;
    float pdf(const Vec3f& wo, const Vec3f& wi) const;
    std::optional<SurfaceSample> sample(const Vec3f& wo, float uc, Point2f u) const;
    RGB fresnel(float cos_theta) const;
};

/// Unpolarised Fresnel reflectance of a conductor of complex index eta + i k.
float fresnel_conductor(float cos_theta, float eta, float k);

}  // namespace loom::render
