#pragma once

// The exact single-circle azimuthal distribution, independent of the sim2d tracer, and
// the bin-by-bin comparison of a simulation against it.

#include <array>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include <loom/sim2d/simulation.h>

namespace loom::test {

inline constexpr double k_pi = 3.14159265358979323846;

inline double fresnel(double cos_i, double eta) {
    double sin_t2 = (1 - cos_i * cos_i) / (eta * eta);
    if (sin_t2 >= 1) return 1;
    double cos_t = std::sqrt(1 - sin_t2);
    double rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    double rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    return (rs * rs + rp * rp) / 2;
}

/// The exact single-circle distribution, written independently of the tracer: for an
/// incident offset b = y / R, gamma = asin b, gamma_t = asin(b / eta'), lobe p leaves at
/// phi_s = pi - 2 gamma + p (2 gamma_t - pi) with energy A_0 = F, A_p = (1-F)^2 F^(p-1)
/// T^p, T = exp(-sigma_a 2 R cos(gamma_t) / cos(theta_t)). Integrated over b by the
/// midpoint rule. Returns [lobe (0..3 = R, TT, TRT, higher)][bin] in intensity units.
inline std::array<std::vector<double>, 4> exact_single_circle(double R, double eta,
                                                              double sigma_a,
                                                              double theta_i, int bins) {
    const double eta_p =
        std::sqrt(eta * eta - std::sin(theta_i) * std::sin(theta_i)) / std::cos(theta_i);
    const double cos_theta_t = std::sqrt(1 - std::pow(std::sin(theta_i) / eta, 2));
    std::array<std::vector<double>, 4> out;
    for (auto& v : out) v.assign(std::size_t(bins), 0.0);
    const int n = 400000;
    const double dphi = 2 * k_pi / bins;
    for (int i = 0; i < n; ++i) {
        double b = -1 + 2 * (i + 0.5) / n;
        double gamma = std::asin(b), gamma_t = std::asin(b / eta_p);
        double F = fresnel(std::cos(theta_i) * std::cos(gamma), eta);
        double T = std::exp(-sigma_a * 2 * R * std::cos(gamma_t) / cos_theta_t);
        double energy = F;
        for (int p = 0; p < 40; ++p) {
            if (p == 1) energy = (1 - F) * (1 - F) * T;
            if (p >= 2) energy *= F * T;
            double phi = k_pi - 2 * gamma + p * (2 * gamma_t - k_pi);
            phi = std::remainder(phi, 2 * k_pi);  // [-pi, pi]
            int bin = std::min(bins - 1, int((phi + k_pi) / dphi));
            out[std::size_t(std::min(p, 3))][std::size_t(bin)] +=
                energy * (1.0 / n) / dphi;
        }
    }
    return out;
}

/// Every lobe and the total of \p sim against \p exact, bin by bin, within 5 Monte Carlo
/// standard deviations (weights <= 1: a bin's variance is at most its mean mass / rays).
inline void expect_matches_exact(const sim2d::Sim2dResult& sim,
                                 const std::array<std::vector<double>, 4>& exact,
                                 long long rays) {
    const int bins = int(sim.intensity.size());
    const double dphi = 2 * k_pi / bins;
    ASSERT_TRUE(sim.lobes);
    for (int lobe = 0; lobe < 4; ++lobe)
        for (int k = 0; k < bins; ++k) {
            double e = exact[lobe][k], s = (*sim.lobes)[lobe][k];
            // Monte Carlo error: weights <= 1, so the variance of a bin's mass is at most
            // its mean over the ray count.
            double sigma = std::sqrt(e * dphi / double(rays)) / dphi;
            EXPECT_NEAR(s, e, 5 * sigma + 2e-4) << "lobe " << lobe << " bin " << k;
        }
    for (int k = 0; k < bins; ++k) {
        double e = exact[0][k] + exact[1][k] + exact[2][k] + exact[3][k];
        EXPECT_NEAR(sim.intensity[k], e,
                    5 * std::sqrt(e * dphi / double(rays)) / dphi + 2e-4);
    }
}

}  // namespace loom::test
