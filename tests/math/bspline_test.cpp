#include <gtest/gtest.h>

#include <loom/math/bspline.h>

namespace loom {

using V = Vec3<double>;

TEST(BSpline, BasisIsAPartitionOfUnityAndNonNegative) {
    for (double t = 0; t <= 1; t += 0.05) {
        auto b = bspline_basis(t);
        EXPECT_NEAR(b[0] + b[1] + b[2] + b[3], 1, 1e-14);
        for (double x : b) EXPECT_GE(x, 0);
        auto d = bspline_basis_derivative(t);
        EXPECT_NEAR(d[0] + d[1] + d[2] + d[3], 0, 1e-14);
        auto dd = bspline_basis_second_derivative(t);
        EXPECT_NEAR(dd[0] + dd[1] + dd[2] + dd[3], 0, 1e-14);
    }
}

TEST(BSpline, ReproducesEvenlySpacedLines) {
    // Uniform knots: evenly spaced collinear control points give a uniformly moving line.
    std::array<V, 4> p = {V(0, 0, 0), V(1, 2, 0), V(2, 4, 0), V(3, 6, 0)};
    for (double t = 0; t <= 1; t += 0.25) {
        EXPECT_NEAR(length(bspline_eval(p, t) - V(1 + t, 2 + 2 * t, 0)), 0, 1e-14);
        EXPECT_NEAR(length(bspline_derivative(p, t) - V(1, 2, 0)), 0, 1e-14);
    }
}

TEST(BSpline, DerivativesMatchFiniteDifferences) {
    std::array<V, 4> p = {V(0, 0, 0), V(1, 3, -1), V(2, -1, 2), V(5, 1, 0)};
    const double e = 1e-5;
    for (double t = 0.1; t < 1; t += 0.2) {
        V fd = (bspline_eval(p, t + e) - bspline_eval(p, t - e)) / (2 * e);
        EXPECT_NEAR(length(bspline_derivative(p, t) - fd), 0, 1e-8);
        V fd2 = (bspline_derivative(p, t + e) - bspline_derivative(p, t - e)) / (2 * e);
        EXPECT_NEAR(length(bspline_second_derivative(p, t) - fd2), 0, 1e-8);
    }
}

TEST(BSpline, ConsecutiveSegmentsJoinC2) {
    std::array<V, 5> c = {V(0, 0, 0), V(1, 2, 0), V(3, 1, 1), V(4, -2, 0), V(6, 0, 2)};
    std::array<V, 4> a = {c[0], c[1], c[2], c[3]}, b = {c[1], c[2], c[3], c[4]};
    EXPECT_NEAR(length(bspline_eval(a, 1.0) - bspline_eval(b, 0.0)), 0, 1e-14);
    EXPECT_NEAR(length(bspline_derivative(a, 1.0) - bspline_derivative(b, 0.0)), 0,
                1e-14);
    EXPECT_NEAR(
        length(bspline_second_derivative(a, 1.0) - bspline_second_derivative(b, 0.0)), 0,
        1e-13);
}

TEST(BSpline, BezierConversionIsExactAndInvertible) {
    std::array<V, 4> p = {V(0, 0, 0), V(1, 3, -1), V(2, -1, 2), V(5, 1, 0)};
    std::array<V, 4> b = bspline_to_bezier(p);
    for (double t = 0; t <= 1; t += 0.125) {
        double s = 1 - t;
        V bez = b[0] * (s * s * s) + b[1] * (3 * s * s * t) + b[2] * (3 * s * t * t)
                + b[3] * (t * t * t);
        EXPECT_NEAR(length(bez - bspline_eval(p, t)), 0, 1e-13);
    }
    std::array<V, 4> back = bezier_to_bspline(b);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(length(back[i] - p[i]), 0, 1e-13);
}

}  // namespace loom
