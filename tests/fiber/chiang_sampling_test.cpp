#include <gtest/gtest.h>

#include <loom/fiber/chiang.h>

#include "support/statistics.h"

namespace loom::fiber {

using V = Vec3<double>;
using S = Spectrum<double, 3>;

namespace {
struct Case {
    double beta_m, beta_n, alpha_deg, sigma_a, h, theta_o_deg;
};

test::Chi2Result chi2_for(const Case& k, int n_samples, int theta_bins, int phi_bins,
                          std::uint64_t seed) {
    ChiangParams<double, 3> p;
    p.beta_m = k.beta_m;
    p.beta_n = k.beta_n;
    p.alpha = k.alpha_deg;
    p.sigma_a = S(k.sigma_a, 2 * k.sigma_a, 4 * k.sigma_a);
    ChiangBcsdf<double, 3> c(p);
    const V wo = direction_from_angles(radians(k.theta_o_deg), 0.7);
    return test::chi2_test_sphere(
        [&](Rng& rng) -> std::optional<V> {
            auto s = c.sample(k.h, wo, rng.uniform_double(),
                              {rng.uniform_double(), rng.uniform_double()});
            if (!s) return std::nullopt;
            return s->wi;
        },
        [&](const V& wi) { return c.pdf(k.h, wo, wi); }, n_samples, theta_bins, phi_bins,
        seed);
}
}  // namespace

// Chi-square goodness of fit of sample() against pdf(), as in pbrt's and Mitsuba's BSDF
// tests: roughness from moderate to high, tilt, absorption (which reweights the lobes),
// grazing and head-on offsets.
TEST(ChiangSampling, SampleMatchesPdfChiSquare) {
    const Case cases[] = {
        {0.3, 0.3, 0, 0.0, 0.0, 0},    {0.3, 0.5, 2, 0.5, 0.4, 30},
        {0.5, 0.3, 5, 2.0, -0.8, -45}, {0.7, 0.7, 0, 0.1, 0.95, 60},
        {0.4, 0.9, -3, 1.0, -0.2, 10}, {0.9, 0.4, 2, 0.0, 1.0, -70},
    };
    const double level = test::sidak_level(0.01, int(std::size(cases)));
    std::uint64_t seed = 0;
    for (const Case& k : cases) {
        auto r = chi2_for(k, 400000, 40, 80, ++seed);
        EXPECT_GT(r.p_value, level)
            << "beta_m " << k.beta_m << " beta_n " << k.beta_n << " alpha " << k.alpha_deg
            << " h " << k.h << " theta_o " << k.theta_o_deg << ": " << r.summary;
    }
}

// A deliberately wrong density must fail the same test: the harness has power.
TEST(ChiangSampling, ChiSquareDetectsAWrongPdf) {
    ChiangParams<double, 3> p;
    ChiangBcsdf<double, 3> c(p), wider([&] {
        auto q = p;
        q.beta_n = 0.36;  // 20 % rougher
        return q;
    }());
    const V wo = direction_from_angles(0.3, 0.0);
    auto r = test::chi2_test_sphere(
        [&](Rng& rng) -> std::optional<V> {
            auto s = c.sample(0.3, wo, rng.uniform_double(),
                              {rng.uniform_double(), rng.uniform_double()});
            return s ? std::optional<V>(s->wi) : std::nullopt;
        },
        [&](const V& wi) { return wider.pdf(0.3, wo, wi); }, 400000, 40, 80, 99);
    EXPECT_LT(r.p_value, 1e-6) << r.summary;
}

TEST(ChiangSampling, PdfIntegratesToOne) {
    ChiangParams<double, 3> p;
    p.beta_m = 0.4;
    p.beta_n = 0.5;
    p.sigma_a = S(0.3);
    ChiangBcsdf<double, 3> c(p);
    const V wo = direction_from_angles(0.5, 1.0);
    // Midpoint rule in (sin theta, phi), where d omega = d(sin theta) d phi.
    const int nu = 400, nv = 800;
    double sum = 0;
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            double s = -1 + 2 * (i + 0.5) / nu;
            double phi = -Pi + 2 * Pi * (j + 0.5) / nv;
            sum += c.pdf(-0.4, wo, direction_from_angles(std::asin(s), phi));
        }
    EXPECT_NEAR(sum * (2.0 / nu) * (2 * Pi / nv), 1, 2e-3);
}

}  // namespace loom::fiber
