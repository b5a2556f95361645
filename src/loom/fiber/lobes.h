#pragma once

#include <array>
#include <utility>

#include <loom/math/special.h>
#include <loom/math/spectrum.h>

namespace loom::fiber {

// Building blocks of the lobe-decomposed fiber BCSDFs (Chiang et al. 2016 and the thread
// model of Xia et al. eq. 4): longitudinal M_p, azimuthal N_p and their roughness maps.
// Angles follow fiber_frame.h.

/// \brief Longitudinal variance v of the d'Eon term for Chiang's roughness beta_m in (0,
/// 1]: v = (0.726 beta_m + 0.812 beta_m^2 + 3.7 beta_m^20)^2 (Chiang et al. 2016, eq. 7).
template <typename T>
T longitudinal_variance(const T& beta_m) {
    using std::pow;
    return sqr(T(0.726) * beta_m + T(0.812) * sqr(beta_m) + T(3.7) * pow(beta_m, 20));
}

/// \brief Logistic scale s for Chiang's azimuthal roughness beta_n in (0, 1]:
/// s = sqrt(pi/8) (0.265 beta_n + 1.194 beta_n^2 + 5.372 beta_n^22) (Chiang et al. 2016,
/// eq. 8).
template <typename T>
T azimuthal_scale(const T& beta_n) {
    using std::pow;
    return T(0.626657069)
           * (T(0.265) * beta_n + T(1.194) * sqr(beta_n) + T(5.372) * pow(beta_n, 22));
}

/// \brief d'Eon et al. 2011's longitudinal scattering function of variance v,
/// M(theta_i, theta_o) = exp(-sin_i sin_o / v) I0(cos_i cos_o / v) / (2 v sinh(1/v)),
/// normalised so that its integral against cos(theta_i) d theta_i is 1; with its sampling
/// routine (d'Eon et al. 2011, sec. 4). The v-dependent factors are computed once.
template <typename T>
class LongitudinalLobe {
public:
    LongitudinalLobe() = default;
    explicit LongitudinalLobe(T v) : m_v(v), m_inv_v(T(1) / v) {
        using std::exp, std::log, std::sinh;
        // For v <= 0.1, sinh(1/v) overflows: keep the normalisation as a logarithm,
        // log(1 / (2 v sinh(1/v))) ~ -1/v - log(v).
        m_log_domain = value_of(v) <= 0.1;
        m_norm =
            m_log_domain ? T(-m_inv_v - log(v)) : T(T(1) / (T(2) * v * sinh(m_inv_v)));
        m_exp_minus_2_over_v = exp(T(-2) * m_inv_v);
    }

    T variance() const { return m_v; }

    /// M for the given angles (cos theta_o may be the scale-tilted one).
    T eval(const T& cos_theta_i, const T& cos_theta_o, const T& sin_theta_i,
           const T& sin_theta_o) const {
        using std::exp;
        T a = cos_theta_i * cos_theta_o * m_inv_v;
        T b = sin_theta_i * sin_theta_o * m_inv_v;
        if (!m_log_domain) return exp(-b) * bessel_i0(a) * m_norm;
        if (value_of(a) <= 12) return bessel_i0(a) * exp(m_norm - b);
        return exp(a - b + m_norm) * bessel_i0_scaled(a);
    }

    /// \brief sin(theta_i) sampled about the mirror of theta_o from (u0, u1) in [0,1)^2.
    /// pbrt-v4's floor of 1e-5 on u0 keeps the logarithm finite.
    T sample_sin_theta_i(const T& u0, const T& u1, const T& sin_theta_o,
                         const T& cos_theta_o) const {
        using std::cos, std::log;
        T uf = value_of(u0) < 1e-5 ? T(1e-5) : u0;
        T cos_theta = T(1) + m_v * log(uf + (T(1) - u0) * m_exp_minus_2_over_v);
        T sin_theta = safe_sqrt(T(1) - sqr(cos_theta));
        T cos_phi = cos(T(2 * Pi) * u1);
        return clamp(T(-cos_theta * sin_theta_o + sin_theta * cos_phi * cos_theta_o), -1,
                     1);
    }

private:
    T m_v{}, m_inv_v{}, m_norm{}, m_exp_minus_2_over_v{};
    bool m_log_domain = false;
};

/// \brief Lobe-selection probabilities of the fiber models' sampling: A_p's channel
/// average over their sum (pbrt-v4's ApPdf); all zero if no lobe carries energy.
template <typename T, int N, std::size_t P>
std::array<T, P> lobe_selection(const std::array<Spectrum<T, N>, P>& attenuation) {
    std::array<T, P> pdf;
    T sum = T(0);
    for (std::size_t p = 0; p < P; ++p) sum += (pdf[p] = attenuation[p].average());
    if (value_of(sum) > 0)
        for (T& x : pdf) x /= sum;
    return pdf;
}

/// The refraction geometry of one hit on a circular cross-section (see single_chord()).
template <typename T>
struct Chord {
    T gamma_o;  ///< asin(h): incidence angle in the normal plane
    T gamma_t;  ///< asin(h / eta'): refracted angle in the normal plane
    T length;   ///< 3D length of one chord, in units of the circle's radius
};

/// \brief Refraction of a ray at offset \p h into a cylinder of index \p eta, seen at
/// longitudinal angle theta (given as sin and cos): the in-plane angle follows the
/// Bravais index eta' = sqrt(eta^2 - sin^2 theta) / cos theta, and one chord has 3D
/// length 2 cos gamma_t / cos theta_t (sin theta_t = sin theta / eta) per unit radius.
template <typename T>
Chord<T> single_chord(const T& h, const T& sin_theta, const T& cos_theta, const T& eta) {
    T cos_theta_t = safe_sqrt(T(1) - sqr(T(sin_theta / eta)));
    T eta_p = safe_sqrt(T(sqr(eta) - sqr(sin_theta))) / cos_theta;
    T sin_gamma_t = clamp(T(h / eta_p), -1, 1);
    return {safe_asin(h), safe_asin(sin_gamma_t),
            T(T(2) * safe_sqrt(T(1) - sqr(sin_gamma_t)) / cos_theta_t)};
}

/// \brief Azimuthal deflection of lobe p for a ray entering at gamma_o and refracting to
/// gamma_t: Phi = 2 p gamma_t - 2 gamma_o + p pi (Chiang et al. 2016, eq. 9).
template <typename T>
T lobe_deflection(int p, const T& gamma_o, const T& gamma_t) {
    return T(2 * p) * gamma_t - T(2) * gamma_o + T(p * Pi);
}

/// \brief Azimuthal scattering N_p: the trimmed logistic \p lobe around the deflection of
/// lobe \p p, evaluated at relative azimuth \p dphi = phi_i - phi_o.
template <typename T>
T azimuthal_scattering(const T& dphi, int p, const TrimmedLogistic<T>& lobe,
                       const T& gamma_o, const T& gamma_t) {
    return lobe.pdf(wrap_angle(T(dphi - lobe_deflection(p, gamma_o, gamma_t))));
}

/// \brief Sin/cos of the outgoing longitudinal angle rotated by the cuticle scale tilt
/// for lobe p (pbrt-v4's form: R by -2 alpha, TT by +alpha, TRT by +4 alpha; higher
/// orders are untilted).
///
/// \param sin_2k_alpha, cos_2k_alpha sin and cos of alpha, 2 alpha and 4 alpha.
/// \return (sin theta_o', |cos theta_o'|).
template <typename T>
std::pair<T, T> tilted_outgoing(int p, const T& sin_theta_o, const T& cos_theta_o,
                                const std::array<T, 3>& sin_2k_alpha,
                                const std::array<T, 3>& cos_2k_alpha) {
    using std::abs;
    T s, c;
    switch (p) {
        case 0:
            s = sin_theta_o * cos_2k_alpha[1] - cos_theta_o * sin_2k_alpha[1];
            c = cos_theta_o * cos_2k_alpha[1] + sin_theta_o * sin_2k_alpha[1];
            break;
        case 1:
            s = sin_theta_o * cos_2k_alpha[0] + cos_theta_o * sin_2k_alpha[0];
            c = cos_theta_o * cos_2k_alpha[0] - sin_theta_o * sin_2k_alpha[0];
            break;
        case 2:
            s = sin_theta_o * cos_2k_alpha[2] + cos_theta_o * sin_2k_alpha[2];
            c = cos_theta_o * cos_2k_alpha[2] - sin_theta_o * sin_2k_alpha[2];
            break;
        default:
            s = sin_theta_o;
            c = cos_theta_o;
    }
    return {s, abs(c)};
}

/// sin and cos of alpha, 2 alpha, 4 alpha by double-angle recursion (alpha in radians).
template <typename T>
std::pair<std::array<T, 3>, std::array<T, 3>> scale_tilt_terms(const T& alpha) {
    using std::cos, std::sin;
    std::array<T, 3> s, c;
    s[0] = sin(alpha);
    c[0] = cos(alpha);
    for (int i = 1; i < 3; ++i) {
        s[i] = T(2) * c[i - 1] * s[i - 1];
        c[i] = sqr(c[i - 1]) - sqr(s[i - 1]);
    }
    return {s, c};
}

}  // namespace loom::fiber
