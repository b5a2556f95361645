// Long statistical runs of the thread BCSDF (CTest label "slow"); thread_test.cpp and
// thread_sampling_test.cpp run the same checks at smaller counts.

#include <array>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include <loom/fiber/furnace.h>
#include <loom/fiber/thread.h>
#include <loom/math/sampling.h>

#include "support/statistics.h"

namespace loom::fiber {

namespace {
using V = Vec3<double>;
using L3 = std::array<double, 3>;

template <typename T>
ThreadParams<T, 3> make_params(L3 alpha, L3 beta, L3 lambda, L3 sigma_a) {
    ThreadParams<T, 3> p;
    for (int i = 0; i < 3; ++i) {
        p.beta_m[i] = T(alpha[i]);
        p.beta_n[i] = T(beta[i]);
        p.scale.lambda[i] = T(lambda[i]);
        p.sigma_a[i] = T(sigma_a[i]);
    }
    return p;
}

/// (1/2) int_{-1}^{1} exp(-sigma_a 2 cos gamma_t / cos theta_t) dh, midpoint rule.
double mean_transmittance(double theta_o, double eta, double sigma_a) {
    const double s = std::sin(theta_o), c = std::cos(theta_o);
    const double eta_p = std::sqrt(eta * eta - s * s) / c;
    const double cos_theta_t = std::sqrt(1 - s * s / (eta * eta));
    const int n = 20000;
    double sum = 0;
    for (int i = 0; i < n; ++i) {
        const double sin_gamma_t = (-1 + 2 * (i + 0.5) / n) / eta_p;
        sum += std::exp(-sigma_a * 2 * std::sqrt(1 - sin_gamma_t * sin_gamma_t)
                        / cos_theta_t);
    }
    return sum / n;
}
}  // namespace

// 27 cases: three roughnesses of each kind, three offsets, lambdas and wo varying with
// them, the tilt 0, 2 or 4 degrees in turn; 2,000,000 samples on 60 x 120 bins.
TEST(ThreadSlow, SampleMatchesPdfChiSquareManyCases) {
    struct Case {
        L3 alpha, beta, lambda;
        double h, theta_o, tilt;
    };
    std::vector<Case> cases;
    for (double a : {0.15, 0.4, 0.8})
        for (double b : {0.2, 0.5, 0.9})
            for (double h : {-0.9, 0.0, 0.6})
                cases.push_back({{a, 0.7 * a + 0.1, 1.1 * a},
                                 {b, 0.8 * b + 0.05, 1.1 * b > 1 ? 1.0 : 1.1 * b},
                                 {0.1 + 0.3 * a, 0.6 - 0.4 * b, 0.3 + 0.2 * h},
                                 h,
                                 40 * h + 10 * a,
                                 2.0 * double(cases.size() % 3)});
    const double level = test::sidak_level(0.01, int(cases.size()));
    std::uint64_t seed = 500;
    for (const Case& k : cases) {
        ThreadParams<double, 3> p =
            make_params<double>(k.alpha, k.beta, k.lambda, {0.3, 0.6, 1.2});
        p.tilt = k.tilt;
        ThreadBcsdf<double, 3> t(p);
        const V wo = direction_from_angles(radians(k.theta_o), -0.4);
        auto r = test::chi2_test_sphere(
            [&](Rng& rng) -> std::optional<V> {
                auto s = t.sample(k.h, wo, rng.uniform_double(),
                                  {rng.uniform_double(), rng.uniform_double()});
                return s ? std::optional<V>(s->wi) : std::nullopt;
            },
            [&](const V& wi) { return t.pdf(k.h, wo, wi); }, 2000000, 60, 120, ++seed);
        EXPECT_GT(r.p_value, level)
            << "alpha " << k.alpha[0] << " beta " << k.beta[0] << " h " << k.h << " tilt "
            << k.tilt << ": " << r.summary;
    }
}

// At the renderer's float precision every sample weight is sum_p A_tp (grey absorption).
TEST(ThreadSlow, FloatSampleWeightsEqualTheAttenuationSum) {
    Rng rng(501, 0);
    for (double a : {0.1, 0.4, 0.9})
        for (double sigma : {0.0, 0.5}) {
            ThreadBcsdf<float, 3> t(make_params<float>(
                {a, a, a}, {0.3, 0.6, 0.9}, {0.2, 0.5, 0.3}, {sigma, sigma, sigma}));
            for (int i = 0; i < 100000; ++i) {
                const Vec3<float> wo = sample_uniform_sphere(
                    Point2<float>{rng.uniform_float(), rng.uniform_float()});
                const float h = 2 * rng.uniform_float() - 1;
                auto s = t.sample(h, wo, rng.uniform_float(),
                                  {rng.uniform_float(), rng.uniform_float()});
                ASSERT_TRUE(s && s->pdf > 0) << a << " " << sigma;
                const auto ap = t.attenuation(h, wo);
                const float total = ap[0][0] + ap[1][0] + ap[2][0];
                for (int c = 0; c < 3; ++c)
                    ASSERT_NEAR(s->value[c] / s->pdf, total, 1e-5f * total)
                        << a << " " << sigma;
            }
        }
}

// Uniform-estimator furnace over a roughness grid and three theta_o: the lambda sum
// without absorption, lambda_0 + (lambda_1 + lambda_2) E_h[T_r] (quadrature) with it.
TEST(ThreadSlow, FurnaceUniformSweep) {
    const L3 lambda = {0.25, 0.5, 0.25};
    for (double a : {0.2, 0.5, 0.9})
        for (double b : {0.2, 0.5, 0.9})
            for (double sigma : {0.0, 0.7}) {
                Bcsdf m = ThreadBcsdf<Float, 3>(make_params<Float>(
                    {a, a, a}, {b, b, b}, lambda, {sigma, sigma, sigma}));
                for (double theta_o : {0.0, 45.0, 80.0}) {
                    FurnaceOptions o;
                    o.theta_o_deg = theta_o;
                    o.samples = 1 << 20;
                    o.seed = 502;
                    o.estimator = FurnaceEstimator::Uniform;
                    FurnaceResult r = directional_albedo(m, o);
                    const double exact =
                        lambda[0]
                        + (lambda[1] + lambda[2])
                              * mean_transmittance(radians(theta_o), 1.55, sigma);
                    for (int c = 0; c < 3; ++c)
                        EXPECT_NEAR(r.albedo[c], exact, 4 * double(r.std_error[c]) + 1e-4)
                            << "alpha " << a << " beta " << b << " sigma_a " << sigma
                            << " theta_o " << theta_o;
                }
            }
}

// Eq. 5 with lambda_2 = 1 / (cos theta + 0.005) + 0.1 (about 45 at 89.5 degrees): the
// guarded albedo stays at or below 1 over a fine sweep up to grazing, both estimators.
TEST(ThreadSlow, EnergyGuardSweepToGrazing) {
    for (double sigma : {0.0, 0.2}) {
        ThreadParams<Float, 3> p = make_params<Float>(
            {0.3, 0.4, 0.5}, {0.3, 0.5, 0.7}, {0, 0, 0}, {sigma, 2 * sigma, 4 * sigma});
        p.scale.form = ScaleForm::Eq5;
        p.scale.r0a = 0.1f, p.scale.r0b = 0.1f, p.scale.r0c = 0.2f;
        p.scale.r1a = 0.7f;
        p.scale.r2a = 1, p.scale.r2b = 0.005f, p.scale.r2c = 0.1f;
        Bcsdf m = ThreadBcsdf<Float, 3>(p);
        for (double theta_o = -89.5; theta_o < 90; theta_o += 8.5)
            for (auto e : {FurnaceEstimator::Sampled, FurnaceEstimator::Uniform}) {
                FurnaceOptions o;
                o.theta_o_deg = theta_o;
                o.samples = 1 << 19;
                o.seed = 503;
                o.estimator = e;
                FurnaceResult r = directional_albedo(m, o);
                for (int c = 0; c < 3; ++c)
                    EXPECT_LE(r.albedo[c], 1 + std::max(4 * double(r.std_error[c]), 1e-4))
                        << "sigma_a " << sigma << " theta_o " << theta_o;
            }
    }
}

}  // namespace loom::fiber
