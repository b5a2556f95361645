#pragma once

#include <cmath>

#include <loom/math/scalar.h>
#include <loom/math/vec.h>

namespace loom::fiber {

/// \brief The outgoing direction wo (fiber frame, fiber_frame.h) in the terms the lobe
/// models use, and the two maps between wi and its relative azimuth dphi = phi_i - phi_o.
template <typename T>
struct OutgoingDirection {
    T sin_theta,
        cos_theta;  ///< cos theta_o, floored at 1e-6: the Bravais index divides by it
    T cos_phi, sin_phi;  ///< wo's azimuthal direction; (1, 0) for wo along the fiber

    explicit OutgoingDirection(const Vec3<T>& wo) {
        sin_theta = clamp(wo.x, -1, 1);
        cos_theta = safe_sqrt(T(1) - sqr(sin_theta));
        if (value_of(cos_theta) < 1e-6) cos_theta = T(1e-6);
        T perp = safe_sqrt(T(sqr(wo.y) + sqr(wo.z)));
        cos_phi = value_of(perp) > 0 ? T(wo.y / perp) : T(1);
        sin_phi = value_of(perp) > 0 ? T(wo.z / perp) : T(0);
    }

    /// phi_i - phi_o of \p wi, from the projections (one atan2, not two).
    T relative_azimuth(const Vec3<T>& wi) const {
        using std::atan2;
        return atan2(T(cos_phi * wi.z - sin_phi * wi.y),
                     T(cos_phi * wi.y + sin_phi * wi.z));
    }

    /// The direction at longitudinal angle theta_i (sin, cos) and relative azimuth \p
    /// dphi.
    Vec3<T> incident(const T& sin_theta_i, const T& cos_theta_i, const T& dphi) const {
        using std::cos, std::sin;
        T c = cos(dphi), s = sin(dphi);
        return {sin_theta_i, cos_theta_i * (cos_phi * c - sin_phi * s),
                cos_theta_i * (sin_phi * c + cos_phi * s)};
    }
};

}  // namespace loom::fiber
