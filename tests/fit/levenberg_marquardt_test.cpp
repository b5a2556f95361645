#include <cmath>

#include <gtest/gtest.h>

#include <loom/fit/levenberg_marquardt.h>

namespace loom::fit {
namespace {

/// Normal equations of residuals r(u) with Jacobian rows j(u) (n columns).
NormalEquations normal_equations(const std::vector<double>& r,
                                 const std::vector<std::vector<double>>& j) {
    const std::size_t n = j.front().size();
    NormalEquations e{0, std::vector<double>(n * n, 0.0), std::vector<double>(n, 0.0)};
    for (std::size_t k = 0; k < r.size(); ++k) {
        e.loss += r[k] * r[k];
        for (std::size_t a = 0; a < n; ++a) {
            e.jtr[a] += j[k][a] * r[k];
            for (std::size_t b = 0; b < n; ++b) e.jtj[a * n + b] += j[k][a] * j[k][b];
        }
    }
    return e;
}

/// Rosenbrock's function as the residuals 10 (u1 - u0^2) and 1 - u0.
NormalEquations rosenbrock(std::span<const double> u) {
    return normal_equations({10 * (u[1] - u[0] * u[0]), 1 - u[0]},
                            {{-20 * u[0], 10}, {-1, 0}});
}

TEST(LevenbergMarquardt, FollowsRosenbrocksValleyInAFewSteps) {
    // Adam needs tens of thousands of steps here (adam_test.cpp).
    LevenbergMarquardtOptions options;
    options.max_evaluations = 60;
    options.tolerance = 1e-12;
    const LevenbergMarquardtResult r =
        minimize_levenberg_marquardt(rosenbrock, {-1.2, 1}, options);
    EXPECT_NEAR(r.u[0], 1, 1e-6);
    EXPECT_NEAR(r.u[1], 1, 1e-6);
    EXPECT_LT(r.loss, 1e-12);
    EXPECT_LT(r.evaluations, 60);
}

TEST(LevenbergMarquardt, RecoversAnExponentialDecayFromItsSamples) {
    // y = a e^{-b x} sampled without noise: the fit must return a = 2.5, b = 0.7.
    const double a = 2.5, b = 0.7;
    LeastSquares f = [&](std::span<const double> u) {
        std::vector<double> r;
        std::vector<std::vector<double>> j;
        for (int i = 0; i < 20; ++i) {
            const double x = 0.25 * i, e = std::exp(-u[1] * x);
            r.push_back(u[0] * e - a * std::exp(-b * x));
            j.push_back({e, -u[0] * x * e});
        }
        return normal_equations(r, j);
    };
    const LevenbergMarquardtResult r = minimize_levenberg_marquardt(f, {1, 0.1}, {});
    EXPECT_TRUE(r.converged);
    EXPECT_NEAR(r.u[0], a, 1e-5);
    EXPECT_NEAR(r.u[1], b, 1e-5);
}

TEST(LevenbergMarquardt, RejectsNonFiniteStepsAndKeepsTheBestPoint) {
    // r = sqrt(u) - 1 is NaN for u < 0; the undamped first step from u = 9 lands at
    // -3 (Gauss-Newton on sqrt overshoots), which must be rejected, not taken.
    LeastSquares f = [](std::span<const double> u) {
        const double s = std::sqrt(u[0]);
        return normal_equations({s - 1}, {{0.5 / s}});
    };
    LevenbergMarquardtOptions options;
    options.initial_damping = 0;
    options.max_evaluations = 60;
    const LevenbergMarquardtResult r = minimize_levenberg_marquardt(f, {9}, options);
    EXPECT_TRUE(std::isfinite(r.loss));
    EXPECT_NEAR(r.u[0], 1, 1e-4);
}

TEST(LevenbergMarquardt, StopsWhenAskedAndReturnsTheBestPointSoFar) {
    int calls = 0;
    LevenbergMarquardtOptions options;
    options.stop = [&] { return calls >= 3; };
    LeastSquares f = [&](std::span<const double> u) {
        ++calls;
        return rosenbrock(u);
    };
    const LevenbergMarquardtResult r =
        minimize_levenberg_marquardt(f, {-1.2, 1}, options);
    EXPECT_EQ(calls, 3);
    EXPECT_EQ(r.evaluations, 3);
    EXPECT_LE(r.loss, rosenbrock(std::vector<double>{-1.2, 1}).loss);
}

}  // namespace
}  // namespace loom::fit
