#include <cmath>

#include <gtest/gtest.h>

#include <loom/core/rng.h>
#include <loom/math/sampling.h>
#include <loom/render/hit_point.h>

namespace loom::render {
namespace {

/// One straight fiber of radius \p r along x from c - (1.5, 0, 0) to c + (0.5, 0, 0) (a
/// uniform B-spline with collinear, evenly spaced control points is a straight segment).
Scene straight_fiber(float r, Point3f c) {
    Scene s;
    CurveSet fiber;
    for (int k = -1; k <= 5; ++k) {
        fiber.points.push_back({c.x - 1.5f + 0.5f * float(k), c.y, c.z});
        fiber.radii.push_back(r);
    }
    fiber.strand_begin = {0};
    s.materials.push_back(Diffuse{});
    s.shapes.push_back({fiber, 0, RGB(0)});
    return s;
}

// Issue 7: no shadow acne and no missed TT paths on radius-0.001 fibers. A ray leaving a
// convex fiber never meets it again, so every ray spawned from a hit, in any direction
// (through the fiber included), must miss the scene; and the hit point's frame must be
// the fiber frame: x along the fiber, y the outward normal facing the viewer.
class ThinFiberSpawn : public testing::TestWithParam<float> {};

TEST_P(ThinFiberSpawn, RaysLeavingAFiberNeverHitItAgain) {
    const float r = GetParam();
    const Point3f c(3, 2, 1);
    const Scene s = straight_fiber(r, c);
    const Accel accel(s);
    Rng rng(5, 0);
    int hits = 0, self_hits = 0;
    for (int i = 0; i < 4000; ++i) {
        // A ray from a random direction towards a random point near the axis, away from
        // the fiber's ends (Embree's round curves are open tubes there).
        const Vec3f dir =
            sample_uniform_sphere(Point2f{rng.uniform_float(), rng.uniform_float()});
        if (std::abs(dir.x) > 0.95f) continue;  // nearly along the fiber
        const Point3f target(c.x - 0.5f + 0.8f * (rng.uniform_float() - 0.5f),
                             c.y + 1.8f * r * (rng.uniform_float() - 0.5f),
                             c.z + 1.8f * r * (rng.uniform_float() - 0.5f));
        const Point3f o = target - dir * 2.0f;
        const std::optional<Hit> hit = accel.intersect(o, dir, 0, float(Infinity));
        if (!hit) continue;
        ++hits;
        const HitPoint v = make_hit_point(s, accel, *hit, o, dir);
        EXPECT_NEAR(std::abs(v.shading.frame.x.x), 1, 1e-4);
        EXPECT_LE(dot(v.ng, dir), 0);
        const float from_axis = std::hypot(v.p.y - c.y, v.p.z - c.z);
        EXPECT_NEAR(from_axis, r, 0.02f * r);
        for (int k = 0; k < 8; ++k) {
            const Vec3f w =
                sample_uniform_sphere(Point2f{rng.uniform_float(), rng.uniform_float()});
            const Point3f from = spawn_origin(v, w);
            if (accel.intersect(from, w, 0, float(Infinity))) ++self_hits;
        }
    }
    EXPECT_GT(hits, 1000);
    EXPECT_EQ(self_hits, 0);
}

INSTANTIATE_TEST_SUITE_P(Radius, ThinFiberSpawn, testing::Values(0.001f, 0.01f, 0.1f));

// Vertex normals that point apart (here +z and -z) cancel where they interpolate to zero;
// the face normal shades there, never a NaN frame.
TEST(TriangleShading, CancellingVertexNormalsFallBackToTheFaceNormal) {
    Scene s;
    TriangleMesh mesh;
    mesh.positions = {{-1, -1, 0}, {3, -1, 0}, {-1, 3, 0}};
    mesh.normals = {{0, 0, 1}, {0, 0, -1}, {0, 0, 1}};
    mesh.triangles = {{0, 1, 2}};
    s.materials.push_back(Diffuse{});
    s.shapes.push_back({mesh, 0, RGB(0)});
    const Accel accel(s);
    // Barycentrics (b1, b2) = (0.5, 0.25): the normals sum to zero there.
    const Point3f o(1, 0, 1);
    const Vec3f d(0, 0, -1);
    const std::optional<Hit> hit = accel.intersect(o, d, 0, 10);
    ASSERT_TRUE(hit);
    const HitPoint v = make_hit_point(s, accel, *hit, o, d);
    EXPECT_NEAR(std::abs(v.shading.frame.z.z), 1, 1e-6);
    EXPECT_TRUE(std::isfinite(v.shading.frame.x.x) && std::isfinite(v.shading.frame.y.y));
}

}  // namespace
}  // namespace loom::render
