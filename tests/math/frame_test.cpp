#include <gtest/gtest.h>

#include <loom/core/rng.h>
#include <loom/math/frame.h>
#include <loom/math/sampling.h>

namespace loom {

namespace {
void expect_orthonormal(const Frame<double>& f) {
    EXPECT_NEAR(length(f.x), 1, 1e-12);
    EXPECT_NEAR(length(f.y), 1, 1e-12);
    EXPECT_NEAR(length(f.z), 1, 1e-12);
    EXPECT_NEAR(dot(f.x, f.y), 0, 1e-12);
    EXPECT_NEAR(dot(f.y, f.z), 0, 1e-12);
    // Right-handed.
    Vec3<double> c = cross(f.x, f.y);
    EXPECT_NEAR(length(c - f.z), 0, 1e-12);
}
}  // namespace

TEST(Frame, FromZIsOrthonormalAndRoundTrips) {
    Rng rng(1, 0);
    for (int i = 0; i < 200; ++i) {
        Vec3<double> n = sample_uniform_sphere(
            Point2<double>{rng.uniform_double(), rng.uniform_double()});
        if (i == 0) n = {0, 0, -1};  // the branch cut of the construction
        if (i == 1) n = {0, 0, 1};
        Frame<double> f = Frame<double>::from_z(n);
        expect_orthonormal(f);
        EXPECT_NEAR(length(f.z - n), 0, 1e-12);
        Vec3<double> v(0.3, -0.5, 0.8);
        EXPECT_NEAR(length(f.to_world(f.to_local(v)) - v), 0, 1e-12);
        EXPECT_NEAR(f.to_local(n).z, 1, 1e-12);
    }
}

TEST(Frame, FromXYKeepsXAndOrthogonalisesY) {
    Vec3<double> x = normalize(Vec3<double>(1, 2, 3));
    Frame<double> f = Frame<double>::from_xy(x, Vec3<double>(0, 1, 0));
    expect_orthonormal(f);
    EXPECT_NEAR(length(f.x - x), 0, 1e-12);
    EXPECT_GT(f.y.y, 0);  // y keeps the side of the hint
}

TEST(Vec, PointsAndVectorsCompose) {
    Point3<double> p(1, 2, 3), q(4, 6, 3);
    Vec3<double> d = q - p;
    EXPECT_EQ(p + d, q);
    EXPECT_DOUBLE_EQ(length(d), 5);
    EXPECT_DOUBLE_EQ(distance(p, q), 5);
    EXPECT_EQ(cross(Vec3<double>(1, 0, 0), Vec3<double>(0, 1, 0)), Vec3<double>(0, 0, 1));
}

}  // namespace loom
