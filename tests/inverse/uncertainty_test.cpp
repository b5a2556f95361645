// Standard errors and loose directions from the normal equations
// (inverse/uncertainty.h), against linear least squares worked by hand.

#include <cmath>

#include <gtest/gtest.h>

#include <loom/inverse/uncertainty.h>

namespace loom::inverse {
namespace {

/// The normal equations of the residuals A u - b (m x 2, row-major A).
fit::NormalEquations normal_of(const std::vector<std::array<double, 2>>& a,
                               const std::vector<double>& b, std::array<double, 2> u) {
    fit::NormalEquations ne{0, std::vector<double>(4, 0.0), std::vector<double>(2, 0.0)};
    for (std::size_t i = 0; i < a.size(); ++i) {
        const double r = a[i][0] * u[0] + a[i][1] * u[1] - b[i];
        ne.loss += r * r;
        for (int j = 0; j < 2; ++j) {
            ne.jtr[std::size_t(j)] += a[i][std::size_t(j)] * r;
            for (int k = 0; k < 2; ++k)
                ne.jtj[std::size_t(2 * j + k)] +=
                    a[i][std::size_t(j)] * a[i][std::size_t(k)];
        }
    }
    return ne;
}

const std::vector<fit::ParameterSpec> k_specs = {{"a", 1, 0, 100}, {"b", 1, 0, 100}};

// Well determined: u = x, and the standard errors those of ordinary least squares,
// sqrt(s^2 (A^T A)^-1_ii), for the variance s^2 that makes one standard error raise the
// loss by 1 % (the weak prior adds 1/4 to a precision of thousands).
TEST(Uncertainty, MatchesOrdinaryLeastSquares) {
    std::vector<std::array<double, 2>> a;
    std::vector<double> b;
    for (int i = 0; i < 40; ++i) {
        a.push_back({1.0, double(i) / 10});
        b.push_back(2 + 0.5 * i / 10.0 + (i % 2 ? 0.01 : -0.01));
    }
    // The least-squares solution.
    double s00 = 0, s01 = 0, s11 = 0, t0 = 0, t1 = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        s00 += a[i][0] * a[i][0], s01 += a[i][0] * a[i][1], s11 += a[i][1] * a[i][1];
        t0 += a[i][0] * b[i], t1 += a[i][1] * b[i];
    }
    const double det = s00 * s11 - s01 * s01;
    const std::array<double, 2> u = {(s11 * t0 - s01 * t1) / det,
                                     (s00 * t1 - s01 * t0) / det};
    const fit::NormalEquations ne = normal_of(a, b, u);
    const double s2 = 0.01 * ne.loss;
    const std::vector<double> x = {u[0], u[1]}, identity = {1, 0, 0, 1};
    const Uncertainty got = uncertainty(ne, k_specs, x, identity);
    ASSERT_EQ(got.parameters.size(), 2u);
    EXPECT_NEAR(got.parameters[0].standard_error, std::sqrt(s2 * s11 / det),
                1e-3 * std::sqrt(s2 * s11 / det));
    EXPECT_NEAR(got.parameters[1].standard_error, std::sqrt(s2 * s00 / det),
                1e-3 * std::sqrt(s2 * s00 / det));
    EXPECT_TRUE(got.loose.empty());
}

// Two parameters that only appear as their sum: the photos fix a + b, not a - b. The
// loose direction is (1, -1) / sqrt 2 with the prior's spread; the parameters' errors
// are large, and the map x = G u carries them (G = 3: three times the error).
TEST(Uncertainty, FindsTheCombinationTheDataLeaveLoose) {
    std::vector<std::array<double, 2>> a;
    std::vector<double> b;
    for (int i = 0; i < 30; ++i) {
        a.push_back({1.0, 1.0});
        b.push_back(4 + (i % 2 ? 0.01 : -0.01));
    }
    const std::array<double, 2> u = {2, 2};
    const fit::NormalEquations ne = normal_of(a, b, u);
    const std::vector<double> x = {2, 2}, identity = {1, 0, 0, 1}, triple = {3, 0, 0, 3};
    const Uncertainty got = uncertainty(ne, k_specs, x, identity);
    ASSERT_EQ(got.loose.size(), 1u);
    const LooseDirection& d = got.loose.front();
    ASSERT_EQ(d.weights.size(), 2u);
    EXPECT_NEAR(std::abs(d.weights[0].second), std::sqrt(0.5), 1e-6);
    EXPECT_NEAR(d.weights[0].second, -d.weights[1].second, 1e-6);
    // Along it only the prior (sd 2 in u) holds: sd 2 of the scale 2.
    EXPECT_NEAR(d.relative_error, 1.0, 1e-3);
    EXPECT_NE(d.describe().find("- 1 "), std::string::npos) << d.describe();
    EXPECT_NEAR(got.parameters[0].standard_error, std::sqrt(2.0), 1e-3);
    const Uncertainty scaled = uncertainty(ne, k_specs, x, triple);
    EXPECT_NEAR(scaled.parameters[0].standard_error, 3 * std::sqrt(2.0), 1e-3);
}

}  // namespace
}  // namespace loom::inverse
