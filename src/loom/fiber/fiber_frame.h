#pragma once

#include <loom/math/frame.h>

namespace loom::fiber {

// THE angle convention of every fiber and thread scattering model in Loom, written once.
//
// Fiber frame at a hit point on a fiber (a cylinder of radius r around its axis):
//   x = t, the unit fiber tangent (the direction of increasing curve parameter);
//   y = n, the unit surface normal at the hit point, made orthogonal to t;
//   z = t x n, so (x, y, z) is right-handed.
// For a direction w (unit, pointing away from the fiber, for both wo and wi), in this
// frame:
//   theta, the longitudinal angle, is measured from the normal plane (the y-z plane)
//     towards +t: sin(theta) = w.x, theta in [-pi/2, pi/2]. Along the fiber theta = +-90
//     deg.
//   phi, the azimuth, is measured in the normal plane from n towards z:
//     phi = atan2(w.z, w.y), in (-pi, pi]. The surface normal has phi = 0.
//   h, the offset across the fiber, is sin(gamma_o) with gamma_o = phi_o the azimuth of
//   wo:
//     h = wo.z / sqrt(wo.y^2 + wo.z^2), in [-1, 1]. Geometrically the hit point p lies at
//     signed distance h * r from the axis along the direction wo x t:
//     h = (p - axis) . (wo x t) / (r |wo_perp|). h = 0 when wo is along the normal (a
//     head-on hit), h = +-1 at the silhouette, and h > 0 when wo is turned from n towards
//     z.
// The models take wo, wi in any frame whose x axis is t (they use phi_i - phi_o only) and
// h separately; FiberFrame below is the one frame in which h also equals offset_h(wo).
//
// Mapping to sim2d (DESIGN.md): sim2d's cross-section plane (x_s, y_s) is the fiber's
// normal plane with x_s -> y and y_s -> z (orientation kept). Its rays travel along +x_s,
// so the direction towards the light is wi = -y (phi_i = pi), and a ray leaving with exit
// azimuth phi_s = atan2(d_y, d_x) has wo at phi_o = phi_s. The models' relative azimuth
// is therefore
//   dphi = phi_i - phi_o = pi - phi_s (wrapped to [-pi, pi]), and phi_s = pi - dphi:
// sim2d's forward direction phi_s = 0 is dphi = pi (TT), straight back phi_s = +-pi is
// dphi = 0 (R at h = 0). Densities per radian carry over unchanged (|d dphi / d phi_s| =
// 1). sim2d's offsets uniform over the diameter correspond, by reciprocity, to h uniform
// in
// [-1, 1]: at theta_i = 0 its intensity is (1/2) int_{-1}^{1} sum_p A_p N_p(pi - phi_s)
// dh.

/// \brief The local frame of a fiber hit (the convention above).
template <typename T>
struct FiberFrame {
    Frame<T> frame;

    /// \param tangent Unit fiber tangent t.
    /// \param normal  Surface normal at the hit; only its part orthogonal to t is used.
    FiberFrame(const Vec3<T>& tangent, const Vec3<T>& normal)
        : frame(Frame<T>::from_xy(tangent, normal)) {}

    Vec3<T> to_local(const Vec3<T>& w) const { return frame.to_local(w); }
    Vec3<T> to_world(const Vec3<T>& w) const { return frame.to_world(w); }
};

/// sin(theta) of a local direction: its component along the fiber.
template <typename T>
T sin_theta(const Vec3<T>& w) {
    return w.x;
}

/// The longitudinal angle theta in [-pi/2, pi/2] of a local direction.
template <typename T>
T theta(const Vec3<T>& w) {
    return safe_asin(w.x);
}

/// cos(theta) >= 0 of a local direction.
template <typename T>
T cos_theta(const Vec3<T>& w) {
    return safe_sqrt(T(1) - sqr(w.x));
}

/// Azimuth phi of a local direction, measured from y towards z.
template <typename T>
T azimuth(const Vec3<T>& w) {
    using std::atan2;
    return atan2(w.z, w.y);
}

/// The unit local direction with longitudinal angle \p theta and azimuth \p phi.
template <typename T>
Vec3<T> direction_from_angles(T theta, T phi) {
    using std::cos, std::sin;
    return {sin(theta), cos(theta) * cos(phi), cos(theta) * sin(phi)};
}

/// \brief The offset h of a hit seen from \p wo, given in the FiberFrame of that hit.
/// \return h in [-1, 1]; 0 if wo is along the fiber (no azimuth defined).
template <typename T>
T offset_h(const Vec3<T>& wo) {
    using std::sqrt;
    T perp2 = sqr(wo.y) + sqr(wo.z);
    if (value_of(perp2) <= 0) return T(0);
    return clamp(wo.z / sqrt(perp2), -1, 1);
}

/// sim2d exit azimuth phi_s -> the models' relative azimuth phi_i - phi_o.
template <typename T>
T sim2d_phi_to_bcsdf_dphi(T phi_s) {
    return wrap_angle(T(Pi) - phi_s);
}

/// \brief Histogram bins under the same map: sim2d's bin k of N, phi_s in [-pi + k w, -pi
/// + (k+1) w) with w = 2 pi / N, is dphi in (pi - (k+1) w, pi - k w], i.e. the models'
/// bin [j w, (j+1) w] (dphi modulo 2 pi) with j = N - 1 - k. The map is its own inverse.
inline int sim2d_bin_to_dphi_bin(int k, int bins) {
    return bins - 1 - k;
}

/// The models' relative azimuth phi_i - phi_o -> sim2d exit azimuth phi_s.
template <typename T>
T bcsdf_dphi_to_sim2d_phi(T dphi) {
    return wrap_angle(T(Pi) - dphi);
}

}  // namespace loom::fiber
