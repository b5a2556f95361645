// Long statistical runs of the Chiang fiber at pbrt-v3's sample counts and beyond (CTest
// label "slow"); the fast suite runs the same checks at smaller counts.

#include <gtest/gtest.h>

#include <loom/fiber/chiang.h>
#include <loom/math/sampling.h>

#include "support/statistics.h"

namespace loom::fiber {

using V = Vec3<double>;

namespace {
const double k_betas[] = {0.1, 0.3, 0.5, 0.7, 0.9};

template <typename T>
ChiangBcsdf<T, 3> make(double beta_m, double beta_n, double sigma_a = 0,
                       double alpha = 0) {
    ChiangParams<T, 3> p;
    p.beta_m = T(beta_m);
    p.beta_n = T(beta_n);
    p.sigma_a = Spectrum<T, 3>(T(sigma_a));
    p.alpha = T(alpha);
    return ChiangBcsdf<T, 3>(p);
}
template <typename T>
Vec3<T> random_direction(Rng& rng) {
    return sample_uniform_sphere(Point2<T>{rng.uniform<T>(), rng.uniform<T>()});
}
}  // namespace

// pbrt-v3's WhiteFurnace (300,000 samples) for three wo, and a scale tilt.
TEST(ChiangSlow, WhiteFurnaceUniformFullSweep) {
    Rng rng(21, 0);
    for (int k = 0; k < 3; ++k) {
        V wo = random_direction<double>(rng);
        for (double beta_m : k_betas)
            for (double beta_n : k_betas) {
                auto c = make<double>(beta_m, beta_n, 0, k == 2 ? 3 : 0);
                const int n = 1000000;
                double sum = 0;
                for (int i = 0; i < n; ++i) {
                    double h = -1 + 2 * rng.uniform_double();
                    sum += c.eval(h, wo, random_direction<double>(rng)).average();
                }
                double avg = sum / (n * uniform_sphere_pdf<double>());
                EXPECT_GE(avg, 0.95) << beta_m << " " << beta_n;
                EXPECT_LE(avg, 1.05) << beta_m << " " << beta_n;
            }
    }
}

// pbrt-v3's SamplingWeights tolerance (0.999, 1.001), at the renderer's float precision.
TEST(ChiangSlow, FloatSampleWeightsAreOne) {
    Rng rng(22, 0);
    for (double beta_m : k_betas)
        for (double beta_n : {0.4, 0.6, 0.8}) {
            auto c = make<float>(beta_m, beta_n, 0, 2);
            for (int i = 0; i < 100000; ++i) {
                Vec3<float> wo = random_direction<float>(rng);
                float h = -1 + 2 * rng.uniform_float();
                auto s = c.sample(h, wo, rng.uniform_float(),
                                  {rng.uniform_float(), rng.uniform_float()});
                ASSERT_TRUE(s && s->pdf > 0);
                float w = s->value.average() / s->pdf;
                ASSERT_GT(w, 0.999f) << beta_m << " " << beta_n;
                ASSERT_LT(w, 1.001f) << beta_m << " " << beta_n;
            }
        }
}

TEST(ChiangSlow, SampleMatchesPdfChiSquareManyCases) {
    struct Case {
        double beta_m, beta_n, alpha, sigma_a, h, theta_o;
    };
    std::vector<Case> cases;
    for (double bm : {0.2, 0.4, 0.8})
        for (double bn : {0.25, 0.5, 0.9})
            for (double h : {-0.9, 0.0, 0.6})
                cases.push_back({bm, bn, 2, 0.4, h, 35 * h});
    const double level = test::sidak_level(0.01, int(cases.size()));
    std::uint64_t seed = 100;
    for (const Case& k : cases) {
        auto c = make<double>(k.beta_m, k.beta_n, k.sigma_a, k.alpha);
        V wo = direction_from_angles(radians(k.theta_o), -0.4);
        auto r = test::chi2_test_sphere(
            [&](Rng& rng) -> std::optional<V> {
                auto s = c.sample(k.h, wo, rng.uniform_double(),
                                  {rng.uniform_double(), rng.uniform_double()});
                return s ? std::optional<V>(s->wi) : std::nullopt;
            },
            [&](const V& wi) { return c.pdf(k.h, wo, wi); }, 2000000, 60, 120, ++seed);
        EXPECT_GT(r.p_value, level)
            << k.beta_m << " " << k.beta_n << " h " << k.h << ": " << r.summary;
    }
}

}  // namespace loom::fiber
