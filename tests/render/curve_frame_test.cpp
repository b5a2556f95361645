#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include <loom/core/rng.h>
#include <loom/fiber/fiber_frame.h>
#include <loom/math/sampling.h>
#include <loom/render/curve_split.h>
#include <loom/render/hit_point.h>

namespace loom::render {
namespace {

// Issue 21: the fiber frame at hits on strongly curved round B-splines, checked against
// an independent computation. A round curve of constant radius r is the surface at
// distance r from its axis, so at a hit p the axis point nearest p is where the
// surface's normal starts: found here on the exact uniform cubic B-spline, in double
// precision, by a scan and Newton's method on (c(s) - p) . c'(s) = 0. The tangent is
// c'(s), the normal p - c(s), and h follows from them (fiber_frame.h).

/// A uniform cubic B-spline (one strand) in double precision.
class ExactBspline {
public:
    explicit ExactBspline(std::vector<Eigen::Vector3d> points)
        : m_points(std::move(points)) {}

    int segments() const { return int(m_points.size()) - 3; }

    /// The curve (k = 0), its first (k = 1) or second (k = 2) derivative at s in
    /// [0, segments()].
    Eigen::Vector3d at(double s, int k = 0) const {
        const int i = std::clamp(int(std::floor(s)), 0, segments() - 1);
        const double u = s - i;
        std::array<double, 4> b{};
        if (k == 0) {
            b = {(1 - u) * (1 - u) * (1 - u) / 6, (3 * u * u * u - 6 * u * u + 4) / 6,
                 (-3 * u * u * u + 3 * u * u + 3 * u + 1) / 6, u * u * u / 6};
        } else if (k == 1) {
            b = {-(1 - u) * (1 - u) / 2, (3 * u * u - 4 * u) / 2,
                 (-3 * u * u + 2 * u + 1) / 2, u * u / 2};
        } else {
            b = {1 - u, 3 * u - 2, -3 * u + 1, u};
        }
        Eigen::Vector3d c = Eigen::Vector3d::Zero();
        for (int j = 0; j < 4; ++j) c += b[std::size_t(j)] * m_points[std::size_t(i + j)];
        return c;
    }

    /// The parameter of the axis point nearest \p p (a scan of \p per_segment points per
    /// segment, then Newton's method).
    double closest(const Eigen::Vector3d& p, int per_segment = 256) const {
        double best = 0, best_d2 = Infinity;
        const int scan = per_segment * segments();
        for (int j = 0; j <= scan; ++j) {
            const double s = double(segments()) * j / scan;
            if (const double d2 = (at(s) - p).squaredNorm(); d2 < best_d2)
                best = s, best_d2 = d2;
        }
        for (int it = 0; it < 20; ++it) {
            const Eigen::Vector3d e = at(best) - p, d1 = at(best, 1), d2 = at(best, 2);
            const double f = e.dot(d1), df = d1.squaredNorm() + e.dot(d2);
            best = std::clamp(best - f / df, 0.0, double(segments()));
        }
        return best;
    }

private:
    std::vector<Eigen::Vector3d> m_points;
};

struct CurvedFiber {
    const char* name;
    double bend_radius;  ///< the axis's radius of curvature, in fiber radii
    float radius;
    int points_per_turn;
    bool split;  ///< whether its segments are long enough to be split (curve_split.h)
};

class CurvedFiberFrame : public testing::TestWithParam<CurvedFiber> {};

// A helix whose axis bends with radius of curvature R (a few fiber radii: a yarn curving
// over a crossing).
TEST_P(CurvedFiberFrame, MatchesTheExactCurvesClosestPoint) {
    const CurvedFiber c = GetParam();
    // Turns 3 r apart: they do not touch.
    const double r = c.radius, R = c.bend_radius * r, pitch = 3 * r;
    // Control points on a regular n-gon: the B-spline through them passes its knots at
    // (4 + 2 cos(2 pi / n)) / 6 of the polygon's radius, so the axis has radius about R.
    const int n = c.points_per_turn;
    const double control_radius = 6 * R / (4 + 2 * std::cos(2 * Pi / n));
    std::vector<Eigen::Vector3d> control;
    Scene scene;
    CurveSet fiber;
    for (int k = 0; k < 3 * n + 3; ++k) {
        const double a = 2 * Pi * k / n;
        control.emplace_back(control_radius * std::cos(a), control_radius * std::sin(a),
                             pitch * k / n);
        fiber.points.push_back({float(control.back().x()), float(control.back().y()),
                                float(control.back().z())});
        fiber.radii.push_back(c.radius);
    }
    fiber.strand_begin = {0};
    CubicControls first;
    for (int k = 0; k < 4; ++k)
        first.row(k) << fiber.points[std::size_t(k)].x, fiber.points[std::size_t(k)].y,
            fiber.points[std::size_t(k)].z, c.radius;
    ASSERT_EQ(split_count(first) > 1, c.split) << split_count(first);
    scene.materials.push_back(Diffuse{});
    scene.shapes.push_back({fiber, 0, RGB(0)});
    const Accel accel(scene);
    const ExactBspline axis(control);

    // The axis's curvature radius, measured: the test is about strongly curved fibers.
    const double mid = 0.5 * axis.segments();
    const Eigen::Vector3d d1 = axis.at(mid, 1), d2 = axis.at(mid, 2);
    const double bend = std::pow(d1.norm(), 3) / d1.cross(d2).norm();
    EXPECT_LT(bend, 1.2 * c.bend_radius * r);

    Rng rng(21, 0);
    int hits = 0;
    double worst_distance = 0, worst_tangent = 0, worst_normal = 0, worst_h = 0;
    for (int i = 0; i < 20000 && hits < 3000; ++i) {
        // Rays from all directions at points near the axis, away from the strand's ends.
        const double s = 1 + (axis.segments() - 2) * double(rng.uniform_float());
        const Vec3f dir =
            sample_uniform_sphere(Point2f{rng.uniform_float(), rng.uniform_float()});
        const Eigen::Vector3d jitter(rng.uniform_float() - 0.5, rng.uniform_float() - 0.5,
                                     rng.uniform_float() - 0.5);
        const Eigen::Vector3d target = axis.at(s) + 1.6 * r * jitter;
        const Point3f o(float(target.x() - 4 * R * dir.x),
                        float(target.y() - 4 * R * dir.y),
                        float(target.z() - 4 * R * dir.z));
        // (A ray from inside a turn would see the fiber from within.)
        const Eigen::Vector3d od(o.x, o.y, o.z);
        if ((axis.at(axis.closest(od)) - od).norm() < 1.01 * r) continue;
        const std::optional<Hit> hit = accel.intersect(o, dir, 0, float(Infinity));
        if (!hit) continue;
        const HitPoint v = make_hit_point(scene, accel, *hit, o, dir);
        const Eigen::Vector3d p(v.p.x, v.p.y, v.p.z);
        const double sc = axis.closest(p);
        if (sc < 1 || sc > axis.segments() - 1) continue;  // near an end: no tube there
        ++hits;
        const Eigen::Vector3d t = axis.at(sc, 1).normalized();
        Eigen::Vector3d normal = p - axis.at(sc);
        worst_distance = std::max(worst_distance, std::abs(normal.norm() - r) / r);
        normal.normalize();
        const Eigen::Vector3d d(dir.x, dir.y, dir.z);
        if (normal.dot(d) > 0) normal = -normal;
        const Vec3f& x = v.shading.frame.x;
        const Vec3f& y = v.shading.frame.y;
        worst_tangent = std::max(
            worst_tangent, std::abs(std::abs(t.dot(Eigen::Vector3d(x.x, x.y, x.z))) - 1));
        worst_normal =
            std::max(worst_normal, 1 - normal.dot(Eigen::Vector3d(y.x, y.y, y.z)));
        // h in the exact frame: wo = -d, h = wo.z / |wo_perp| with z = t x n.
        const Eigen::Vector3d wo = -d, z = t.cross(normal);
        const double wy = wo.dot(normal), wz = wo.dot(z);
        const double h_exact = wz / std::sqrt(wy * wy + wz * wz);
        const double sign = t.dot(Eigen::Vector3d(x.x, x.y, x.z)) > 0 ? 1 : -1;
        const double h_loom = fiber::offset_h(v.shading.frame.to_local(-dir));
        worst_h = std::max(worst_h, std::abs(h_loom - sign * h_exact));
    }
    ASSERT_GT(hits, 1000);
    // Measured: distance within 6e-6 r, 1 - |cos| of both axes below 1.3e-7 (float
    // rounding of unit vectors), h within 2.4e-5.
    EXPECT_LT(worst_distance, 1e-4) << c.name;
    EXPECT_LT(worst_tangent, 1e-6) << c.name;
    EXPECT_LT(worst_normal, 1e-6) << c.name;
    EXPECT_LT(worst_h, 2e-4) << c.name;
}

INSTANTIATE_TEST_SUITE_P(
    Bends, CurvedFiberFrame,
    testing::Values(CurvedFiber{"bent at 1.5 radii", 1.5, 0.3f, 4, false},
                    CurvedFiber{"bent at 3 radii", 3, 0.3f, 8, false},
                    CurvedFiber{"bent at 3 radii, split", 3, 0.3f, 4, true},
                    CurvedFiber{"thin, bent at 12 radii, split", 12, 0.02f, 4, true}),
    [](const testing::TestParamInfo<CurvedFiber>& param) {
        return std::string(param.param.split ? "Split" : "Unsplit") + "BentAt"
               + std::to_string(int(10 * param.param.bend_radius)) + "TenthsOfARadius";
    });

// A ray into a fiber (TT, a shadow ray to the far side) leaves it unblocked wherever the
// straight line does, however the fiber bends. A planar arc bent at 3 radii, seen from
// above; each hit sends rays down through the arc's plane (|w.z| > 0.7), and where the
// exact tube says the line, once out of the fiber, never comes back into it, the ray
// from spawn_origin must reach the sky. (Loom's earlier exit through the far wall of
// the local straight cylinder put 24-29 % of such origins back inside bent fibers.)
TEST(CurvedFiberSpawn, RaysThroughABentFiberAreNotBlockedByIt) {
    const double r = 0.3, R = 3 * r;
    const int n = 16;
    const double control_radius = 6 * R / (4 + 2 * std::cos(2 * Pi / n));
    std::vector<Eigen::Vector3d> control;
    Scene scene;
    CurveSet fiber;
    for (int k = 0; k <= 10; ++k) {
        const double a = 2 * Pi * k / n;
        control.emplace_back(control_radius * std::cos(a), control_radius * std::sin(a),
                             0);
        fiber.points.push_back({float(control.back().x()), float(control.back().y()), 0});
        fiber.radii.push_back(float(r));
    }
    fiber.strand_begin = {0};
    scene.materials.push_back(Diffuse{});
    scene.shapes.push_back({fiber, 0, RGB(0)});
    const Accel accel(scene);
    const ExactBspline axis(control);
    auto from_axis = [&](const Eigen::Vector3d& q) {
        return (axis.at(axis.closest(q, 32)) - q).norm();
    };

    Rng rng(7, 0);
    int free_lines = 0, blocked = 0;
    for (int i = 0; i < 4000 && free_lines < 1500; ++i) {
        const double s = 1 + (axis.segments() - 2) * double(rng.uniform_float());
        const Eigen::Vector3d target =
            axis.at(s)
            + Eigen::Vector3d(1.6 * r * (rng.uniform_float() - 0.5),
                              1.6 * r * (rng.uniform_float() - 0.5), 0);
        const Vec3f dir = normalize(Vec3f(0.6f * (rng.uniform_float() - 0.5f),
                                          0.6f * (rng.uniform_float() - 0.5f), -1));
        const Point3f o = Point3f(float(target.x()), float(target.y()), 0) - dir * 3.0f;
        const std::optional<Hit> hit = accel.intersect(o, dir, 0, float(Infinity));
        if (!hit) continue;
        const HitPoint v = make_hit_point(scene, accel, *hit, o, dir);
        Vec3f w =
            sample_uniform_sphere(Point2f{rng.uniform_float(), rng.uniform_float()});
        if (w.z > 0) w.z = -w.z;
        if (w.z > -0.7f || dot(w, v.ng) >= 0) continue;
        // March the line out of the arc's slab |z| <= r: free if, once out of the tube,
        // it does not come back into it.
        const Eigen::Vector3d p(v.p.x, v.p.y, v.p.z), wd(w.x, w.y, w.z);
        bool left = false, back = false;
        for (double t = 0; p.z() + t * wd.z() > -1.01 * r; t += 0.02 * r) {
            const double d = from_axis(p + t * wd);
            left = left || d > 1.001 * r;
            back = back || (left && d < 0.999 * r);
        }
        if (back) continue;
        ++free_lines;
        if (accel.occluded(spawn_origin(v, w), w, 0, float(Infinity))) ++blocked;
    }
    EXPECT_GT(free_lines, 1000);
    EXPECT_EQ(blocked, 0);
}

}  // namespace
}  // namespace loom::render
