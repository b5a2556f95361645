#include <cmath>

#include <gtest/gtest.h>

#include <loom/core/rng.h>
#include <loom/math/microfacet.h>

#include "support/statistics.h"

namespace loom {
namespace {

using V = Vec3<double>;

V direction(double theta_deg, double phi_deg) {
    double t = radians(theta_deg), p = radians(phi_deg);
    return {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)};
}

// The visible-normal sampler against its density (pole z: the hemisphere's edge falls on
// a bin boundary), for smooth to rough surfaces and grazing to normal incidence.
TEST(Microfacet, VisibleNormalSamplingMatchesItsPdf) {
    struct Case {
        double alpha, theta;
    } cases[] = {{0.1, 0}, {0.1, 60}, {0.3, 30}, {0.6, 80}, {1.0, 45}};
    const double level = test::sidak_level(0.01, int(std::size(cases)));
    for (const Case& c : cases) {
        GgxDistribution<double> ggx(c.alpha);
        V wi = direction(c.theta, 20);
        auto r = test::chi2_test_sphere(
            [&](Rng& rng) -> std::optional<V> {
                return ggx.sample_visible(wi, rng.uniform_double(), rng.uniform_double());
            },
            [&](const V& m) { return ggx.pdf_visible(wi, m); }, 400000, 30, 60, 7, 4, 1);
        EXPECT_GT(r.p_value, level) << "alpha " << c.alpha << " theta " << c.theta << "\n"
                                    << r.summary;
    }
}

TEST(Microfacet, ChiSquareRejectsAWrongRoughness) {
    GgxDistribution<double> ggx(0.3), wrong(0.36);
    V wi = direction(40, 0);
    auto r = test::chi2_test_sphere(
        [&](Rng& rng) -> std::optional<V> {
            return ggx.sample_visible(wi, rng.uniform_double(), rng.uniform_double());
        },
        [&](const V& m) { return wrong.pdf_visible(wi, m); }, 400000, 30, 60, 8, 4, 1);
    EXPECT_LT(r.p_value, 1e-6) << r.summary;
}

// Normalisations: int D(m) cos(theta_m) dm = 1 and int D_wi(m) dm = 1 (midpoint rule in
// (cos theta, phi)).
TEST(Microfacet, DistributionsAreNormalised) {
    for (double alpha : {0.1, 0.4, 1.0}) {
        GgxDistribution<double> ggx(alpha);
        V wi = direction(50, 0);
        const int nc = 4000, np = 200;
        double projected = 0, visible = 0;
        for (int i = 0; i < nc; ++i)
            for (int j = 0; j < np; ++j) {
                double c = (i + 0.5) / nc, phi = 2 * Pi * (j + 0.5) / np;
                double s = std::sqrt(1 - c * c);
                V m(s * std::cos(phi), s * std::sin(phi), c);
                double dw = (1.0 / nc) * (2 * Pi / np);
                projected += ggx.d(m) * c * dw;
                visible += ggx.pdf_visible(wi, m) * dw;
            }
        EXPECT_NEAR(projected, 1, 2e-3) << alpha;
        EXPECT_NEAR(visible, 1, 2e-3) << alpha;
    }
}

TEST(Microfacet, SmithMaskingLimits) {
    GgxDistribution<double> ggx(0.5);
    EXPECT_DOUBLE_EQ(ggx.g1({0, 0, 1}), 1);
    EXPECT_LT(ggx.g1(direction(85, 0)), ggx.g1(direction(30, 0)));
    // G1 = 2 / (1 + sqrt(1 + a^2 tan^2)) at theta = 60: tan^2 = 3.
    EXPECT_NEAR(ggx.g1(direction(60, 0)), 2 / (1 + std::sqrt(1 + 0.25 * 3)), 1e-12);
}

}  // namespace
}  // namespace loom
