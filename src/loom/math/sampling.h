#pragma once

#include <span>
#include <type_traits>

#include <loom/math/vec.h>

namespace loom {

// Warps from [0,1)^2 to common domains, each with the density it produces (per unit area
// or solid angle). Every pair is checked by a chi-square test in tests/math.

/// Uniform point on the unit disc, Shirley-Chiu concentric map; pdf 1/pi.
template <typename T>
Point2<T> sample_uniform_disk_concentric(Point2<T> u) {
    using std::cos, std::sin;
    T ox = T(2) * u.x - T(1), oy = T(2) * u.y - T(1);
    if (ox == T(0) && oy == T(0)) return {T(0), T(0)};
    T r, theta;
    if (std::abs(ox) > std::abs(oy)) {
        r = ox;
        theta = T(Pi / 4) * (oy / ox);
    } else {
        r = oy;
        theta = T(Pi / 2) - T(Pi / 4) * (ox / oy);
    }
    return {r * cos(theta), r * sin(theta)};
}
template <typename T>
constexpr T uniform_disk_pdf() {
    return T(InvPi);
}

namespace detail {
/// The unit vector with cos(theta) = z around +z and azimuth 2 pi u.
template <typename T>
Vec3<T> direction_from_z(T z, T u) {
    using std::cos, std::sin;
    T r = safe_sqrt(T(1) - z * z);
    T phi = T(2 * Pi) * u;
    return {r * cos(phi), r * sin(phi), z};
}
}  // namespace detail

/// Uniform direction on the unit sphere; pdf 1/(4 pi).
template <typename T>
Vec3<T> sample_uniform_sphere(Point2<T> u) {
    return detail::direction_from_z(T(1) - T(2) * u.x, u.y);
}
template <typename T>
constexpr T uniform_sphere_pdf() {
    return T(Inv4Pi);
}

/// Uniform direction on the hemisphere z >= 0; pdf 1/(2 pi).
template <typename T>
Vec3<T> sample_uniform_hemisphere(Point2<T> u) {
    return detail::direction_from_z(u.x, u.y);
}
template <typename T>
constexpr T uniform_hemisphere_pdf() {
    return T(Inv2Pi);
}

/// Cosine-weighted direction on the hemisphere z >= 0 (Malley's method); pdf
/// cos(theta)/pi.
template <typename T>
Vec3<T> sample_cosine_hemisphere(Point2<T> u) {
    Point2<T> d = sample_uniform_disk_concentric(u);
    T z = safe_sqrt(T(1) - d.x * d.x - d.y * d.y);
    return {d.x, d.y, z};
}
template <typename T>
T cosine_hemisphere_pdf(T cos_theta) {
    return cos_theta > T(0) ? cos_theta * T(InvPi) : T(0);
}

/// Uniform direction in the cone around +z with cos(theta) >= cos_theta_max;
/// pdf 1 / (2 pi (1 - cos_theta_max)).
template <typename T>
Vec3<T> sample_uniform_cone(Point2<T> u, T cos_theta_max) {
    return detail::direction_from_z((T(1) - u.x) + u.x * cos_theta_max, u.y);
}
template <typename T>
T uniform_cone_pdf(T cos_theta_max) {
    return T(1) / (T(2 * Pi) * (T(1) - cos_theta_max));
}

/// \brief Picks index i with probability weights[i] / sum(weights).
///
/// \param u         Uniform sample in [0, 1).
/// \param pmf       If non-null, receives the probability of the returned index.
/// \param u_remapped If non-null, receives u rescaled to [0, 1) within the chosen bucket,
/// so
///                  one random number can drive a second decision (pbrt's
///                  SampleDiscrete).
/// \return The index, or -1 if all weights are zero.
template <typename T>
int sample_discrete(std::span<const T> weights, T u,
                    std::type_identity_t<T>* pmf = nullptr,
                    std::type_identity_t<T>* u_remapped = nullptr) {
    T sum = T(0);
    for (const T& w : weights) sum += w;
    if (!(value_of(sum) > 0)) {
        if (pmf) *pmf = T(0);
        return -1;
    }
    T up = u * sum;
    T acc = T(0), start = T(0);
    int chosen = -1;
    for (int i = 0; i < int(weights.size()); ++i) {
        if (!(value_of(weights[i]) > 0)) continue;
        // If rounding leaves up at or past the total, the last positive bucket takes it.
        chosen = i;
        start = acc;
        if (value_of(up) < value_of(acc + weights[i])) break;
        acc += weights[i];
    }
    const T& w = weights[chosen];
    if (pmf) *pmf = w / sum;
    if (u_remapped) {
        using V = decltype(value_of(u));
        *u_remapped = clamp(T((up - start) / w), V(0), std::nextafter(V(1), V(0)));
    }
    return chosen;
}

/// Veach's power heuristic (beta = 2): the MIS weight of a sample drawn with density \p a
/// when the other strategy would have drawn it with density \p b; 0 if both are 0.
inline float power_heuristic(float a, float b) {
    const float a2 = a * a, b2 = b * b;
    return a2 + b2 > 0 ? a2 / (a2 + b2) : 0;
}

}  // namespace loom
