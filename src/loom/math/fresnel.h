#pragma once

#include <loom/math/scalar.h>

namespace loom {

/// \brief Unpolarised Fresnel reflectance of a smooth dielectric interface.
///
/// \param cos_theta_i Cosine of the incidence angle; negative means the ray arrives from
///                    inside, and the interface is then seen with index 1/eta.
/// \param eta         Relative index of refraction, inside over outside.
/// \return Reflectance in [0, 1]; exactly 1 under total internal reflection.
template <typename T>
T fresnel_dielectric(T cos_theta_i, T eta) {
    cos_theta_i = clamp(cos_theta_i, -1, 1);
    if (value_of(cos_theta_i) < 0) {
        eta = T(1) / eta;
        cos_theta_i = -cos_theta_i;
    }
    T sin2_theta_t = (T(1) - sqr(cos_theta_i)) / sqr(eta);
    if (value_of(sin2_theta_t) >= 1) return T(1);
    T cos_theta_t = safe_sqrt(T(1) - sin2_theta_t);
    T r_parl = (eta * cos_theta_i - cos_theta_t) / (eta * cos_theta_i + cos_theta_t);
    T r_perp = (cos_theta_i - eta * cos_theta_t) / (cos_theta_i + eta * cos_theta_t);
    return (sqr(r_parl) + sqr(r_perp)) / T(2);
}

}  // namespace loom
