// Sampling of the thread BCSDF against its density: chi-square goodness of fit on the
// sphere (as chiang_sampling_test.cpp), untilted and tilted, the power of that test, and
// the normalisation of pdf().

#include <array>
#include <cmath>

#include <gtest/gtest.h>

#include <loom/fiber/thread.h>
#include <loom/math/sampling.h>

#include "support/statistics.h"

namespace loom::fiber {

namespace {
using V = Vec3<double>;
using S = Spectrum<double, 3>;
using L3 = std::array<double, 3>;

struct Case {
    L3 alpha, beta, lambda;
    double sigma_a, h, theta_o_deg;
    double tilt = 0;  ///< degrees
};

ThreadBcsdf<double, 3> make(const Case& k) {
    ThreadParams<double, 3> p;
    p.beta_m = k.alpha;
    p.beta_n = k.beta;
    p.scale.form = ScaleForm::Constant;
    p.scale.lambda = k.lambda;
    p.sigma_a = S(k.sigma_a, 2 * k.sigma_a, 4 * k.sigma_a);
    p.tilt = k.tilt;
    return ThreadBcsdf<double, 3>(p);
}

std::optional<V> sampled_direction(const ThreadBcsdf<double, 3>& t, double h, const V& wo,
                                   Rng& rng) {
    auto s = t.sample(h, wo, rng.uniform_double(),
                      {rng.uniform_double(), rng.uniform_double()});
    return s ? std::optional<V>(s->wi) : std::nullopt;
}

test::Chi2Result chi2_for(const Case& k, int n_samples, int theta_bins, int phi_bins,
                          std::uint64_t seed) {
    ThreadBcsdf<double, 3> t = make(k);
    const V wo = direction_from_angles(radians(k.theta_o_deg), 0.7);
    return test::chi2_test_sphere(
        [&](Rng& rng) { return sampled_direction(t, k.h, wo, rng); },
        [&](const V& wi) { return t.pdf(k.h, wo, wi); }, n_samples, theta_bins, phi_bins,
        seed);
}

// Narrow and wide lobes, per-lobe roughness, lambdas that make each lobe the likeliest,
// absorption (which reweights TT and TRT against R), oblique and grazing wo, edge
// offsets.
const Case k_cases[] = {
    {{0.3, 0.3, 0.3}, {0.3, 0.3, 0.3}, {0.2, 0.6, 0.2}, 0.0, 0.0, 0},
    {{0.15, 0.2, 0.25}, {0.15, 0.2, 0.3}, {0.7, 0.2, 0.1}, 0.0, 0.4, 30},
    {{0.8, 0.9, 1.0}, {0.7, 0.9, 1.0}, {0.1, 0.2, 0.7}, 0.5, -0.8, -45},
    {{0.2, 0.6, 0.9}, {0.9, 0.25, 0.5}, {0.3, 0.3, 0.4}, 2.0, 0.95, 60},
    {{0.5, 0.3, 0.4}, {0.4, 0.6, 0.2}, {0.05, 0.9, 0.05}, 0.3, -0.2, -75},
    {{0.4, 0.4, 0.7}, {0.3, 0.5, 0.8}, {0.5, 0.8, 0.3}, 0.1, 1.0, 15},  // guard on
};
}  // namespace

TEST(ThreadSampling, SampleMatchesPdfChiSquare) {
    const double level = test::sidak_level(0.01, int(std::size(k_cases)));
    std::uint64_t seed = 200;
    for (const Case& k : k_cases) {
        auto r = chi2_for(k, 400000, 40, 80, ++seed);
        EXPECT_GT(r.p_value, level)
            << "alpha " << k.alpha[0] << " " << k.alpha[1] << " " << k.alpha[2]
            << " beta " << k.beta[0] << " " << k.beta[1] << " " << k.beta[2] << " lambda "
            << k.lambda[0] << " " << k.lambda[1] << " " << k.lambda[2] << " h " << k.h
            << " theta_o " << k.theta_o_deg << ": " << r.summary;
    }
}

// The same cases with the cuticle tilt at 2 and 4 degrees: theta_i is drawn about each
// lobe's tilted angle, as pdf() evaluates it.
TEST(ThreadSampling, TiltedSampleMatchesPdfChiSquare) {
    const double level = test::sidak_level(0.01, 2 * int(std::size(k_cases)));
    std::uint64_t seed = 220;
    for (double tilt : {2.0, 4.0})
        for (Case k : k_cases) {
            k.tilt = tilt;
            auto r = chi2_for(k, 400000, 40, 80, ++seed);
            EXPECT_GT(r.p_value, level)
                << "tilt " << tilt << " alpha " << k.alpha[0] << " h " << k.h
                << " theta_o " << k.theta_o_deg << ": " << r.summary;
        }
}

// Deliberately wrong densities must fail the same test: a 20 % rougher TT azimuth, and
// lobe probabilities from other lambdas (same lobe shapes).
TEST(ThreadSampling, ChiSquareDetectsAWrongPdf) {
    const Case right = {{0.3, 0.3, 0.3}, {0.3, 0.3, 0.3}, {0.2, 0.6, 0.2}, 0.0, 0.3, 17};
    Case rougher = right, reweighted = right;
    rougher.beta[1] = 0.36;
    reweighted.lambda = {0.25, 0.5, 0.25};
    ThreadBcsdf<double, 3> t = make(right);
    const V wo = direction_from_angles(radians(right.theta_o_deg), 0.0);
    for (const Case& wrong : {rougher, reweighted}) {
        ThreadBcsdf<double, 3> w = make(wrong);
        auto r = test::chi2_test_sphere(
            [&](Rng& rng) { return sampled_direction(t, right.h, wo, rng); },
            [&](const V& wi) { return w.pdf(right.h, wo, wi); }, 400000, 40, 80, 99);
        EXPECT_LT(r.p_value, 1e-6) << r.summary;
    }
}

// int pdf d omega = 1 by Monte Carlo over uniform directions, within 4 standard errors,
// for each case above at tilt 0, 2 and 4 degrees.
TEST(ThreadSampling, PdfIntegratesToOne) {
    Rng rng(300, 0);
    for (double tilt : {0.0, 2.0, 4.0})
        for (Case k : k_cases) {
            k.tilt = tilt;
            ThreadBcsdf<double, 3> t = make(k);
            const V wo = direction_from_angles(radians(k.theta_o_deg), -1.1);
            const int n = 1 << 18;
            double sum = 0, sum_sq = 0;
            for (int i = 0; i < n; ++i) {
                const V wi = sample_uniform_sphere(
                    Point2<double>{rng.uniform_double(), rng.uniform_double()});
                const double x = t.pdf(k.h, wo, wi) / uniform_sphere_pdf<double>();
                sum += x;
                sum_sq += x * x;
            }
            const double mean = sum / n;
            const double std_error = std::sqrt((sum_sq / n - mean * mean) / (n - 1));
            EXPECT_NEAR(mean, 1, 4 * std_error)
                << "h " << k.h << " theta_o " << k.theta_o_deg << " tilt " << tilt;
            EXPECT_GT(std_error, 0);
            EXPECT_LT(std_error, 0.05);  // the check has teeth
        }
}

}  // namespace loom::fiber
