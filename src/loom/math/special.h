#pragma once

#include <loom/math/scalar.h>

namespace loom {

/// \brief Modified Bessel function of the first kind, order 0, by its power series
/// I0(x) = sum_i (x^2/4)^i / (i!)^2, 16 terms in Horner form.
///
/// Accurate to about 1e-5 relative for |x| <= 12 (pbrt's 10 terms leave 2 % at 12);
/// beyond that use log_bessel_i0(). The d'Eon longitudinal term calls it with x <= 12.
template <typename T>
T bessel_i0(const T& x) {
    // 1 / (i!)^2 for i = 0..15.
    static constexpr double c[16] = {1.0,
                                     1.0,
                                     0.25,
                                     1.0 / 36,
                                     1.0 / 576,
                                     1.0 / 14400,
                                     1.0 / 518400,
                                     1.0 / 25401600,
                                     1.0 / 1625702400,
                                     1.0 / 131681894400,
                                     1.0 / 13168189440000,
                                     1.0 / 1593350922240000,
                                     1.0 / 229442532802560000,
                                     1.0 / 3.8775788043632640e19,
                                     1.0 / 7.6000544565519974e21,
                                     1.0 / 1.7100122527241994e24};
    T q = x * x / T(4);
    T sum = T(c[15]);
    for (int i = 14; i >= 0; --i) sum = sum * q + T(c[i]);
    return sum;
}

/// \brief The exponentially scaled Bessel function e^-x I0(x) for x >= 0: the series for
/// x <= 12, else the asymptotic expansion (1 + 1/(8x) + 9/(128x^2)) / sqrt(2 pi x)
/// (relative error < 5e-5 there). Finite for every x, where I0 itself overflows.
template <typename T>
T bessel_i0_scaled(const T& x) {
    using std::exp, std::sqrt;
    if (value_of(x) <= 12) return bessel_i0(x) * exp(-x);
    T inv_x = T(1) / x;
    return (T(1) + inv_x * (T(1.0 / 8) + inv_x * T(9.0 / 128))) / sqrt(T(2 * Pi) * x);
}

/// \brief log I0(x) for x >= 0, from the series or, beyond 12, x + log(bessel_i0_scaled).
///
/// pbrt-v3/v4 use x + (-log 2pi + log(1/x) + 1/(8x))/2 there, which halves the 1/(8x)
/// term (0.5 % error in I0 at x = 12); the full two-term correction is kept here.
template <typename T>
T log_bessel_i0(const T& x) {
    using std::log;
    if (value_of(x) > 12) return x + log(bessel_i0_scaled(x));
    return log(bessel_i0(x));
}

/// \brief The logistic distribution of scale s restricted to [-pi, pi] and renormalised
/// there (Chiang et al. 2016, eq. 12): the azimuthal lobe shape of the fiber models.
///
/// pdf(x) = e^(-|x|/s) / (s (1 + e^(-|x|/s))^2) / (F(pi) - F(-pi)), F(x) =
/// 1/(1+e^(-x/s)). The normalisation depends on s alone and is computed once, at
/// construction.
template <typename T>
class TrimmedLogistic {
public:
    explicit TrimmedLogistic(T s)
        : m_s(s),
          m_inv_s(T(1) / s),
          m_cdf_lo(untrimmed_cdf(T(-Pi))),
          m_mass(untrimmed_cdf(T(Pi)) - m_cdf_lo) {}

    T scale() const { return m_s; }

    /// Density at x in [-pi, pi].
    T pdf(const T& x) const {
        using std::abs, std::exp;
        T e = exp(-abs(x) * m_inv_s);
        return e * m_inv_s / (sqr(T(1) + e) * m_mass);
    }

    /// Distribution function: 0 at -pi, 1 at pi.
    T cdf(const T& x) const { return (untrimmed_cdf(x) - m_cdf_lo) / m_mass; }

    /// The x in [-pi, pi] with cdf(x) = u, for u in [0, 1].
    T sample(const T& u) const {
        using std::log;
        T x = -m_s * log(T(1) / (u * m_mass + m_cdf_lo) - T(1));
        return clamp(x, -Pi, Pi);
    }

private:
    /// 1 / (1 + e^(-x/s)), evaluated with e^(-|x|/s) so that neither it nor its Dual
    /// derivatives overflow for narrow lobes (pi / s beyond 700).
    T untrimmed_cdf(const T& x) const {
        using std::exp;
        if (value_of(x) >= 0) return T(1) / (T(1) + exp(-x * m_inv_s));
        T e = exp(x * m_inv_s);
        return e / (T(1) + e);
    }

    T m_s, m_inv_s, m_cdf_lo, m_mass;
};

}  // namespace loom
