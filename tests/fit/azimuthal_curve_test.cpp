#include <cmath>
#include <numeric>

#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/fit/azimuthal_curve.h>
#include <loom/math/special.h>

#include "support/sim2d_reference.h"

namespace loom::fit {
namespace {

std::vector<double> transmittance(const AzimuthalGeometry& g, double sigma_a) {
    std::vector<double> t(g.h.size());
    for (size_t k = 0; k < t.size(); ++k) t[k] = std::exp(-sigma_a * g.chord[k]);
    return t;
}

double sum(const std::vector<double>& v) {
    return std::accumulate(v.begin(), v.end(), 0.0);
}

TEST(AzimuthalCurve, UnitWeightLobesHoldUnitMass) {
    AzimuthalGeometry g(20, 1.55, 72, 100);
    std::vector<double> one(g.h.size(), 1.0), zero(g.h.size(), 0.0);
    for (int p = 0; p < 3; ++p)
        for (double s : {0.002, 0.02, 0.3, 2.0}) {
            LobeMasses m = logistic_lobe_masses(g, p, s, one, zero);
            EXPECT_NEAR(sum(m.mass), 1, 1e-12) << "p " << p << " s " << s;
            EXPECT_NEAR(sum(m.d_scale), 0, 1e-10) << "p " << p << " s " << s;
            for (double x : m.mass) EXPECT_GE(x, -1e-15);
        }
}

// The bin masses against a brute-force quadrature of the wrapped trimmed logistic
// (TrimmedLogistic::pdf) written without the edge-by-edge distribution function.
TEST(AzimuthalCurve, BinMassesMatchQuadratureOfTheLogistic) {
    const int bins = 36, heights = 8;
    AzimuthalGeometry g(35, 1.55, bins, heights);
    std::vector<double> weight = transmittance(g, 0.7), zero(g.h.size(), 0.0);
    for (int p = 0; p < 3; ++p)
        for (double s : {0.004, 0.05, 0.4, 1.5}) {
            LobeMasses m = logistic_lobe_masses(g, p, s, weight, zero);
            TrimmedLogistic<double> lobe(s);
            const double w = 2 * Pi / bins;
            for (int j = 0; j < bins; ++j) {
                double expected = 0;
                const int steps = 4000;
                for (size_t k = 0; k < g.h.size(); ++k)
                    for (double sign : {1.0, -1.0}) {  // h and its mirror -h
                        double mu = sign * g.deflection[p][k];
                        for (int i = 0; i < steps; ++i) {
                            double x =
                                (j + (i + 0.5) / steps) * w;  // dphi bin [j w, (j+1) w]
                            expected +=
                                weight[k] * lobe.pdf(wrap_angle(x - mu)) * w / steps;
                        }
                    }
                expected /= heights;
                EXPECT_NEAR(m.mass[j], expected, 2e-4 * expected + 1e-9)
                    << "p " << p << " s " << s << " bin " << j;
            }
        }
}

TEST(AzimuthalCurve, DerivativesMatchFiniteDifferences) {
    AzimuthalGeometry g(10, 1.55, 60, 40);
    const double sigma = 0.4;
    for (int p = 0; p < 3; ++p)
        for (double s : {0.006, 0.08, 0.7}) {
            std::vector<double> w = transmittance(g, sigma), dw(w.size());
            for (size_t k = 0; k < w.size(); ++k) dw[k] = -g.chord[k] * w[k];
            LobeMasses m = logistic_lobe_masses(g, p, s, w, dw);
            const double es = 1e-6 * s, eg = 1e-6;
            LobeMasses sp = logistic_lobe_masses(g, p, s + es, w, dw);
            LobeMasses sm = logistic_lobe_masses(g, p, s - es, w, dw);
            std::vector<double> wp = transmittance(g, sigma + eg),
                                wm = transmittance(g, sigma - eg);
            LobeMasses gp = logistic_lobe_masses(g, p, s, wp, dw);
            LobeMasses gm = logistic_lobe_masses(g, p, s, wm, dw);
            for (int j = 0; j < g.bins; ++j) {
                double fd_s = (sp.mass[j] - sm.mass[j]) / (2 * es);
                double fd_g = (gp.mass[j] - gm.mass[j]) / (2 * eg);
                EXPECT_NEAR(m.d_scale[j], fd_s, 1e-5 * (std::abs(fd_s) + 1e-2 / s))
                    << "p " << p << " s " << s << " bin " << j;
                EXPECT_NEAR(m.d_sigma_a[j], fd_g, 1e-6 * (std::abs(fd_g) + 1))
                    << "p " << p << " s " << s << " bin " << j;
            }
        }
}

// With narrow lobes and Chiang's single-fiber attenuations as weights, the model curve is
// the single circle's azimuthal distribution: checks the lobe directions, the h average
// and the sim2d <-> dphi bin mapping against the independent exact integral.
TEST(AzimuthalCurve, NarrowLobesReproduceTheSingleCircle) {
    const int bins = 90;
    const double sigma_sim = 0.02, radius = 10;  // sim2d units: sigma per unit length
    for (double theta : {0.0, 40.0}) {
        auto exact =
            test::exact_single_circle(radius, 1.55, sigma_sim, radians(theta), bins);
        AzimuthalGeometry g(theta, 1.55, bins, 200000);
        const size_t nh = g.h.size();
        std::vector<double> a0(nh), a1(nh), a2(nh), zero(nh, 0.0);
        for (size_t k = 0; k < nh; ++k) {
            double f = g.fresnel[k], t = std::exp(-sigma_sim * radius * g.chord[k]);
            a0[k] = f;
            a1[k] = (1 - f) * (1 - f) * t;
            a2[k] = a1[k] * f * t;
        }
        const std::vector<double>* weights[3] = {&a0, &a1, &a2};
        for (int p = 0; p < 3; ++p) {
            LobeMasses m = logistic_lobe_masses(g, p, 0.002, *weights[p], zero);
            const double w = 2 * Pi / bins;
            for (int k = 0; k < bins; ++k) {
                double model = m.mass[bins - 1 - k] / w;  // dphi bin -> sim2d bin
                double e = exact[p][k];
                EXPECT_NEAR(model, e, 0.02 * e + 2e-3)
                    << "theta " << theta << " lobe " << p << " bin " << k;
            }
        }
    }
}

TEST(AzimuthalCurve, GaussianAndUniformMasses) {
    std::vector<double> mass, d_sigma;
    for (double sigma : {0.05, 0.5, 3.0}) {
        backscatter_gaussian_masses(120, sigma, mass, d_sigma);
        EXPECT_NEAR(sum(mass), 1, 1e-12);
        std::vector<double> mp, mm, unused;
        const double e = 1e-6 * sigma;
        backscatter_gaussian_masses(120, sigma + e, mp, unused);
        backscatter_gaussian_masses(120, sigma - e, mm, unused);
        for (int j = 0; j < 120; ++j) {
            double fd = (mp[j] - mm[j]) / (2 * e);
            EXPECT_NEAR(d_sigma[j], fd, 1e-5 * std::abs(fd) + 1e-8) << sigma << " " << j;
            EXPECT_NEAR(mass[j], mass[119 - j], 1e-12);  // symmetric about dphi = 0
        }
    }
    // The back half-plane |dphi| < pi/2 with 10 bins of 36 deg on [0, 360]: bins 2 and 7
    // straddle 90 and 270 deg by half.
    std::vector<double> u = uniform_masses(10, PiOver2);
    EXPECT_NEAR(sum(u), 1, 1e-12);
    EXPECT_NEAR(u[0], 0.2, 1e-12);
    EXPECT_NEAR(u[2], 0.1, 1e-12);
    EXPECT_DOUBLE_EQ(u[4], 0);
    EXPECT_NEAR(u[7], 0.1, 1e-12);
    EXPECT_NEAR(u[9], 0.2, 1e-12);
    EXPECT_NEAR(uniform_masses(10, Pi)[3], 0.1, 1e-12);
}

TEST(AzimuthalCurve, RejectsBadGeometry) {
    EXPECT_THROW(AzimuthalGeometry(90, 1.55, 360), Error);
    EXPECT_THROW(AzimuthalGeometry(std::nan(""), 1.55, 360), Error);
    EXPECT_THROW(AzimuthalGeometry(0, 0.9, 360), Error);
    EXPECT_THROW(AzimuthalGeometry(0, 1.55, 2), Error);
    EXPECT_THROW(AzimuthalGeometry(0, 1.55, 360, 999), Error);
}

}  // namespace
}  // namespace loom::fit
