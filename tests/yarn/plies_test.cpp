#include <cmath>

#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/yarn/plies.h>

namespace loom::yarn {
namespace {

constexpr double k_pi = 3.14159265358979323846;

double angle_between(const Vec3d& a, const Vec3d& b) {
    return std::atan2(length(cross(a, b)), dot(a, b));
}

TEST(Plies, ParallelTransportIsTheMinimalRotation) {
    const Vec3d from = normalize(Vec3d(1, 2, 0.5)), to = normalize(Vec3d(-0.3, 1, 2));
    EXPECT_NEAR(length(parallel_transport(from, from, to) - to), 0, 1e-12);
    // The rotation axis is left alone, lengths and angles are kept.
    Vec3d axis = normalize(cross(from, to));
    EXPECT_NEAR(length(parallel_transport(axis, from, to) - axis), 0, 1e-12);
    Vec3d v(0.3, -0.7, 0.2);
    EXPECT_NEAR(length(parallel_transport(v, from, to)), length(v), 1e-12);
    EXPECT_NEAR(dot(parallel_transport(v, from, to), to), dot(v, from), 1e-12);
    EXPECT_NEAR(length(parallel_transport(v, from, from) - v), 0, 0);
}

// A planar S-curve (an inflection at every zero of the sine): the parallel-transport
// normal stays the plane's normal, where a Frenet normal would flip sides.
TEST(Plies, FramesDoNotFlipAtInflections) {
    std::vector<Vec3d> p;
    for (int i = 0; i <= 400; ++i) {
        double x = i * 0.025;
        p.emplace_back(x, 0, 0.4 * std::sin(2 * x));
    }
    VertexFrames f = parallel_transport_frames(p, Vec3d(0, 1, 0));
    for (std::size_t i = 0; i < p.size(); ++i) {
        EXPECT_NEAR(f.normal[i].y, 1, 1e-9) << i;
        EXPECT_NEAR(dot(f.tangent[i], f.normal[i]), 0, 1e-12);
        EXPECT_NEAR(length(f.binormal[i]), 1, 1e-12);
    }
}

// Along a helix the frame turns, but never by more than the tangent does from one vertex
// to the next (minimal rotation: no jumps, no spin about the tangent).
TEST(Plies, FramesTurnNoMoreThanTheTangent) {
    std::vector<Vec3d> p;
    for (int i = 0; i <= 300; ++i) {
        double s = i * 0.05;
        p.emplace_back(std::cos(s), std::sin(s), 0.3 * s);
    }
    VertexFrames f = parallel_transport_frames(p, Vec3d(0, 0, 1));
    for (std::size_t i = 1; i < p.size(); ++i) {
        double turn = angle_between(f.tangent[i - 1], f.tangent[i]);
        EXPECT_LE(angle_between(f.normal[i - 1], f.normal[i]), turn + 1e-9) << i;
        EXPECT_NEAR(dot(f.normal[i], f.tangent[i]), 0, 1e-12);
    }
}

TEST(Plies, StraightYarnPliesAreTheHelicesOfEq7) {
    std::vector<Vec3d> axis = {{0, 0, 0}, {0, 0, 3}, {0, 0, 7}};
    VertexFrames f = parallel_transport_frames(axis, Vec3d(1, 0, 0));
    PlyParams pp;
    pp.count = 3;
    pp.radius = 0.25;
    pp.pitch = 2.0;
    pp.phase = 0.4;
    for (int k = 0; k < pp.count; ++k) {
        std::vector<Vec3d> c = ply_points(axis, f, pp, k, 32);
        ASSERT_GE(c.size(), 100u);
        for (const Vec3d& q : c) {
            EXPECT_NEAR(std::hypot(q.x, q.y), pp.radius, 1e-12);
            // n = x, b = t x n = z x x = y: the angle is 2 pi z / pitch + phase_k.
            double expected =
                2 * k_pi * q.z / pp.pitch + pp.phase + 2 * k_pi * k / pp.count;
            double d = std::remainder(std::atan2(q.y, q.x) - expected, 2 * k_pi);
            EXPECT_NEAR(d, 0, 1e-9) << "ply " << k << " z " << q.z;
        }
        EXPECT_NEAR(c.back().z, 7, 1e-12);
    }
    // A negative pitch twists the other way.
    pp.pitch = -2.0;
    std::vector<Vec3d> s = ply_points(axis, f, pp, 0, 32);
    EXPECT_LT(std::atan2(s[1].y, s[1].x) - std::atan2(s[0].y, s[0].x), 0);
}

// Around a flattened yarn the helix is an ellipse: semi-axis R along n, aspect R along b.
TEST(Plies, AspectMakesTheHelixElliptical) {
    std::vector<Vec3d> axis = {{0, 0, 0}, {0, 0, 5}};
    VertexFrames f = parallel_transport_frames(axis, Vec3d(1, 0, 0));
    PlyParams pp;
    pp.radius = 0.1;
    pp.aspect = 2.5;
    pp.pitch = 1.0;
    double widest = 0, tallest = 0;
    for (const Vec3d& q : ply_points(axis, f, pp, 1, 64)) {
        EXPECT_NEAR(
            std::pow(q.x / pp.radius, 2) + std::pow(q.y / (pp.aspect * pp.radius), 2), 1,
            1e-12);
        widest = std::max(widest, std::abs(q.y));
        tallest = std::max(tallest, std::abs(q.x));
    }
    EXPECT_NEAR(widest, 0.25, 1e-3);
    EXPECT_NEAR(tallest, 0.1, 1e-3);
}

TEST(Plies, UniformBsplineFitsAPlyWithinItsTolerance) {
    std::vector<Vec3d> axis;
    for (int i = 0; i <= 60; ++i) axis.emplace_back(i * 0.1, 0, 0.15 * std::sin(i * 0.2));
    VertexFrames f = parallel_transport_frames(axis, Vec3d(0, 1, 0));
    PlyParams pp;
    pp.radius = 0.1;
    pp.pitch = 1.5;
    std::vector<Vec3d> ply = ply_points(axis, f, pp, 1, 24);
    double previous = 1e9;
    for (int n : {16, 32, 64}) {
        BsplineFit fit = fit_uniform_bspline(ply, n);
        ASSERT_EQ(fit.control.size(), std::size_t(n));
        EXPECT_LE(fit.rms_error, fit.max_error);
        EXPECT_LT(fit.max_error, previous);  // more control points, closer fit
        previous = fit.max_error;
    }
    // Four control points per turn are plenty: the error is a small fraction of R_ply.
    BsplineFit fit = fit_uniform_bspline(ply, 4 * 6 * 2 + 3);
    EXPECT_LT(fit.max_error, 0.02 * pp.radius);
    // The curve starts and ends at the data's ends (to the fit's accuracy).
    EXPECT_LT(length(eval_uniform_bspline(fit.control, 0) - ply.front()),
              0.05 * pp.radius);
    EXPECT_LT(length(eval_uniform_bspline(fit.control, double(fit.control.size() - 3))
                     - ply.back()),
              0.05 * pp.radius);
}

TEST(Plies, RejectsDegenerateInput) {
    std::vector<Vec3d> one = {{0, 0, 0}};
    EXPECT_THROW(parallel_transport_frames(one, Vec3d(0, 0, 1)), Error);
    std::vector<Vec3d> repeated = {{0, 0, 0}, {0, 0, 0}, {1, 0, 0}};
    EXPECT_THROW(parallel_transport_frames(repeated, Vec3d(0, 0, 1)), Error);
    std::vector<Vec3d> reverse = {{0, 0, 0}, {1, 0, 0}, {0, 0, 0}};
    EXPECT_THROW(parallel_transport_frames(reverse, Vec3d(0, 0, 1)), Error);
    std::vector<Vec3d> pts = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
    EXPECT_THROW(fit_uniform_bspline(pts, 4), Error);  // fewer points than controls
    EXPECT_THROW(fit_uniform_bspline(pts, 3), Error);
}

}  // namespace
}  // namespace loom::yarn

namespace loom::yarn {
namespace {

// A crimped, non-planar periodic yarn: the frames, plies and B-splines of one period join
// their translated copies without a jump.
TEST(Plies, PeriodicPliesAndSplinesTile) {
    const Vec3d period(0, 6, 0);
    std::vector<Vec3d> yarn;
    for (int i = 0; i < 48; ++i) {
        double s = 6.0 * i / 48;
        yarn.emplace_back(0.1 * std::sin(2 * k_pi * s / 3), s,
                          0.25 * std::cos(2 * k_pi * s / 2));
    }
    VertexFrames f = periodic_frames(yarn, period, Vec3d(0, 0, 1));
    ASSERT_EQ(f.normal.size(), yarn.size() + 1);
    EXPECT_NEAR(length(f.normal.back() - f.normal.front()), 0, 1e-12);
    for (std::size_t i = 1; i < f.normal.size(); ++i) {
        EXPECT_NEAR(dot(f.normal[i], f.tangent[i]), 0, 1e-12);
        // The holonomy correction is spread thin: neighbouring normals stay close.
        EXPECT_LT(angle_between(f.normal[i - 1], f.normal[i]), 0.3) << i;
    }
    PlyParams pp;
    pp.count = 2;
    pp.radius = 0.1;
    pp.pitch = 1.7;  // rounded to a whole number of turns per period
    int turns = 0;
    std::vector<Vec3d> ply = periodic_ply_points(yarn, period, f, pp, 1, 16, &turns);
    EXPECT_EQ(turns, 4);
    // The next period's first point is the first point translated: the gap to it is like
    // any other step.
    double step = length(ply[1] - ply[0]);
    EXPECT_NEAR(length(ply.front() + period - ply.back()), step, 0.5 * step);
    BsplineFit fit = fit_periodic_bspline(ply, period, 4 * turns * 2);
    ASSERT_EQ(fit.control.size(), std::size_t(4 * turns * 2 + 3));
    EXPECT_LT(fit.max_error, 0.05 * pp.radius);
    // Seamless: the last three control points are the first three translated.
    const std::size_t n = fit.control.size() - 3;
    for (int j = 0; j < 3; ++j)
        EXPECT_NEAR(length(fit.control[n + std::size_t(j)]
                           - (fit.control[std::size_t(j)] + period)),
                    0, 1e-9);
}

// Points bunched at the start of a long period leave most control points free: the
// normal equations are singular there, and the fit still passes near every point, with
// finite control points (the sparse factorisation gives way to a pivoting dense one).
TEST(Plies, PeriodicFitWithFreeControlPointsStaysFinite) {
    const Vec3d period(0, 10, 0);
    std::vector<Vec3d> points;
    for (int i = 0; i < 12; ++i)
        points.emplace_back(0.01 * std::sin(0.7 * i), 0.02 * i, 0.01 * std::cos(0.5 * i));
    const BsplineFit fit = fit_periodic_bspline(points, period, 12);
    for (const Vec3d& c : fit.control)
        EXPECT_TRUE(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z));
    EXPECT_LT(fit.max_error, 0.01);
}

}  // namespace
}  // namespace loom::yarn
