#include <cmath>

#include <gtest/gtest.h>

#include <loom/fit/adam.h>

namespace loom::fit {
namespace {

TEST(Adam, FindsTheMinimumOfAnIllScaledQuadratic) {
    // f = sum_i c_i (u_i - m_i)^2 with curvatures spanning 1e4.
    const double c[3] = {1e2, 1, 1e-2}, m[3] = {0.5, -2, 3};
    Objective f = [&](std::span<const double> u, std::span<double> g) {
        double sum = 0;
        for (int i = 0; i < 3; ++i) {
            sum += c[i] * (u[i] - m[i]) * (u[i] - m[i]);
            g[i] = 2 * c[i] * (u[i] - m[i]);
        }
        return sum;
    };
    std::vector<double> lr = {0.1, 0.1, 0.1};
    AdamOptions options;
    options.max_iterations = 20000;
    options.tolerance = 1e-8;
    AdamResult r = minimize_adam(f, {0, 0, 0}, lr, options);
    EXPECT_TRUE(r.converged);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.u[i], m[i], 2e-2) << i;
    EXPECT_LT(r.loss, 1e-4);
}

TEST(Adam, SolvesRosenbrock) {
    Objective f = [](std::span<const double> u, std::span<double> g) {
        double a = 1 - u[0], b = u[1] - u[0] * u[0];
        g[0] = -2 * a - 400 * u[0] * b;
        g[1] = 200 * b;
        return a * a + 100 * b * b;
    };
    std::vector<double> lr = {0.02, 0.02};
    AdamOptions options;
    options.max_iterations = 50000;
    options.tolerance = 1e-9;
    options.patience = 200;
    AdamResult r = minimize_adam(f, {-1.2, 1}, lr, options);
    EXPECT_NEAR(r.u[0], 1, 1e-2);
    EXPECT_NEAR(r.u[1], 1, 2e-2);
}

TEST(Adam, ReturnsTheBestPointAndStopsAtTheIterationLimit) {
    int calls = 0;
    Objective f = [&](std::span<const double> u, std::span<double> g) {
        ++calls;
        g[0] = 2 * u[0];
        return u[0] * u[0];
    };
    std::vector<double> lr = {1e-3};
    AdamOptions options;
    options.max_iterations = 10;
    AdamResult r = minimize_adam(f, {1}, lr, options);
    EXPECT_EQ(calls, 10);
    EXPECT_EQ(r.iterations, 10);
    EXPECT_FALSE(r.converged);
    EXPECT_LT(r.u[0], 1);
    EXPECT_DOUBLE_EQ(r.loss, r.u[0] * r.u[0]);
}

TEST(Adam, BacksOffFromNonFiniteLosses) {
    // A loss that is NaN for u > 0.5: starting at 0 with large steps, Adam must retreat
    // to finite points and still approach the minimum at 0.4.
    Objective f = [](std::span<const double> u, std::span<double> g) {
        if (u[0] > 0.5) {
            g[0] = std::nan("");
            return std::nan("");
        }
        g[0] = 2 * (u[0] - 0.4);
        return (u[0] - 0.4) * (u[0] - 0.4);
    };
    std::vector<double> lr = {0.3};
    AdamOptions options;
    options.lr_reductions = 8;
    AdamResult r = minimize_adam(f, {0}, lr, options);
    EXPECT_TRUE(std::isfinite(r.loss));
    EXPECT_LE(r.u[0], 0.5);
    EXPECT_NEAR(r.u[0], 0.4, 0.05);
}

}  // namespace
}  // namespace loom::fit
