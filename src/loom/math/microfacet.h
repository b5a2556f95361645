#pragma once

#include <cmath>

#include <loom/math/scalar.h>
#include <loom/math/vec.h>

namespace loom {

/// \brief The isotropic GGX (Trowbridge-Reitz) microfacet distribution of roughness
/// \p alpha, in a local frame whose z axis is the macro normal: its normal distribution
/// D, Smith's masking G1, and sampling of the normals visible from a direction with
/// spherical caps (Dupuy & Benyoub 2023, "Sampling Visible GGX Normals with Spherical
/// Caps", CGF 42(8)), whose density is Heitz's visible-normal pdf
/// D_wi(m) = G1(wi) max(0, wi . m) D(m) / wi.z.
template <typename T>
class GgxDistribution {
public:
    explicit GgxDistribution(T alpha) : m_alpha(alpha) {}

    T alpha() const { return m_alpha; }

    /// D(m) = 1 / (pi a^2 cos^4 theta_m (1 + tan^2 theta_m / a^2)^2), m.z > 0.
    T d(const Vec3<T>& m) const {
        if (m.z <= 0) return T(0);
        T a2 = m_alpha * m_alpha;
        T cos2 = m.z * m.z;
        T k = cos2 * (a2 - 1) + 1;  // = cos^2 (1 + tan^2 / a^2) a^2
        return a2 / (T(Pi) * k * k);
    }

    /// Smith's masking G1(w) = 2 / (1 + sqrt(1 + a^2 tan^2 theta)), w.z > 0.
    T g1(const Vec3<T>& w) const {
        if (w.z <= 0) return T(0);
        T cos2 = w.z * w.z;
        T tan2 = std::max(T(0), (1 - cos2) / cos2);
        return T(2) / (1 + std::sqrt(1 + m_alpha * m_alpha * tan2));
    }

    /// Density of sample_visible() per unit solid angle of m.
    T pdf_visible(const Vec3<T>& wi, const Vec3<T>& m) const {
        T cos_im = dot(wi, m);
        if (wi.z <= 0 || cos_im <= 0) return T(0);
        return g1(wi) * cos_im * d(m) / wi.z;
    }

    /// \brief A normal m visible from \p wi (wi.z > 0), from u1, u2 uniform in [0, 1):
    /// stretch wi, sample the spherical cap of the unit hemisphere it sees, add wi and
    /// unstretch.
    Vec3<T> sample_visible(const Vec3<T>& wi, T u1, T u2) const {
        Vec3<T> ws = normalize(Vec3<T>(m_alpha * wi.x, m_alpha * wi.y, wi.z));
        T phi = T(2 * Pi) * u1;
        T z = (1 - u2) * (1 + ws.z) - ws.z;
        T sin_theta = std::sqrt(std::clamp(T(1) - z * z, T(0), T(1)));
        Vec3<T> h(sin_theta * std::cos(phi) + ws.x, sin_theta * std::sin(phi) + ws.y,
                  z + ws.z);
        return normalize(Vec3<T>(m_alpha * h.x, m_alpha * h.y, std::max(T(0), h.z)));
    }

private:
    T m_alpha;
};

}  // namespace loom
