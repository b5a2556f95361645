#include <cmath>

#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/render/camera.h>
#include <loom/render/image_compare.h>

namespace loom::render {
namespace {

/// A w x h image whose pixel (x, y) is (1 + x, 1 + y, 2 + x + y) / 10.
Image ramp(int w, int h) {
    Image im(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            im(x, y) =
                Spectrum<float, 3>(float(1 + x), float(1 + y), float(2 + x + y)) / 10.0f;
    return im;
}

TEST(CompareBlocks, AScaledImageDiffersByItsScale) {
    const Image reference = ramp(16, 12);
    Image image = reference;
    for (auto& p : image.pixels) p *= 1.1f;
    const std::vector<bool> all(reference.pixels.size(), true);
    const BlockComparison same = compare_blocks(reference, reference, all, 4);
    EXPECT_EQ(same.blocks, 12);
    EXPECT_EQ(same.relative_rms, 0);
    EXPECT_EQ(same.mean_ratio, RGB(1));
    const BlockComparison scaled = compare_blocks(image, reference, all, 4);
    EXPECT_NEAR(scaled.relative_rms, 0.1, 1e-6);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(scaled.mean_ratio[c], 1.1, 1e-6);
}

TEST(CompareBlocks, ZeroMeanNoiseWithinABlockAveragesOut) {
    const Image reference = ramp(8, 8);
    Image image = reference;
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) image(x, y) += RGB((x + y) % 2 ? 0.05f : -0.05f);
    const std::vector<bool> all(reference.pixels.size(), true);
    EXPECT_GT(compare_blocks(image, reference, all, 1).relative_rms, 0.05);
    EXPECT_NEAR(compare_blocks(image, reference, all, 2).relative_rms, 0, 1e-6);
}

TEST(CompareBlocks, OnlyBlocksWhollyInTheMaskCount) {
    const Image reference = ramp(8, 8);
    Image image = reference;
    image(0, 0) = RGB(100);  // in the top-left block, which the mask cuts
    std::vector<bool> mask(reference.pixels.size(), true);
    mask[1] = false;  // pixel (1, 0)
    const BlockComparison r = compare_blocks(image, reference, mask, 4);
    EXPECT_EQ(r.blocks, 3);
    EXPECT_EQ(r.relative_rms, 0);
    // 5 x 5 blocks do not fit twice: one block, at the top-left corner, cut by the mask.
    EXPECT_EQ(compare_blocks(image, reference, mask, 5).blocks, 0);
    const std::vector<bool> none(reference.pixels.size(), false);
    const BlockComparison empty = compare_blocks(image, reference, none, 1);
    EXPECT_EQ(empty.blocks, 0);
    EXPECT_EQ(empty.relative_rms, 0);
}

TEST(CompareBlocks, ABlackReferenceGivesZeroNotNaN) {
    const Image reference(4, 4);  // black
    Image image = ramp(4, 4);
    const std::vector<bool> all(reference.pixels.size(), true);
    const BlockComparison r = compare_blocks(image, reference, all, 2);
    EXPECT_EQ(r.blocks, 4);
    EXPECT_EQ(r.relative_rms, 0);
    EXPECT_EQ(r.mean_ratio, RGB(0));
}

TEST(DifferenceSheet, ShowsBothImagesAndFourTimesTheirDifference) {
    const Image left = ramp(5, 3);
    Image right = left;
    right(2, 1) += RGB(0.25f);
    const Image sheet = difference_sheet(left, right);
    ASSERT_EQ(sheet.width, 15);
    ASSERT_EQ(sheet.height, 3);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x) {
            EXPECT_EQ(sheet(x, y), left(x, y));
            EXPECT_EQ(sheet(5 + x, y), right(x, y));
            for (int c = 0; c < 3; ++c)
                EXPECT_FLOAT_EQ(sheet(10 + x, y)[c], x == 2 && y == 1 ? 1.0f : 0.0f);
        }
    EXPECT_THROW(difference_sheet(left, ramp(5, 4)), Error);
}

TEST(CompareBlocks, RefusesMismatchedSizes) {
    const Image a = ramp(8, 8), b = ramp(8, 7);
    const std::vector<bool> mask(a.pixels.size(), true);
    EXPECT_THROW(compare_blocks(a, b, mask, 2), Error);
    EXPECT_THROW(compare_blocks(a, a, std::vector<bool>(3, true), 2), Error);
    EXPECT_THROW(compare_blocks(a, a, mask, 0), Error);
}

// A fabric quad z = 0, |x|, |y| <= 1, half hidden behind a plain sphere: the mask is
// the quad's pixels minus the sphere's, as the analytic ray intersections say.
TEST(FabricPixels, AreThoseWhoseCentreRaySeesTheFabricFirst) {
    Scene s;
    s.camera.to_world = look_at({0.3, -2, 3}, {0, 0, 0}, {0, 0, 1});
    s.camera.fov_deg = 60;
    s.camera.width = s.camera.height = 64;
    TriangleMesh quad;
    quad.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
    quad.triangles = {{0, 1, 2}, {0, 2, 3}};
    s.shapes.push_back({quad, 0, RGB(0), 0});
    const Eigen::Vector3f centre(0.5f, 0, 0.4f);
    const float radius = 0.4f;
    s.shapes.push_back({Sphere{{centre.x(), centre.y(), centre.z()}, radius}, 0, RGB(0)});
    const std::vector<bool> mask = fabric_pixels(s);
    ASSERT_EQ(mask.size(), 64u * 64u);

    const Camera camera(s.camera);
    int checked = 0, on_fabric = 0, behind_sphere = 0;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            Point3f o;
            Vec3f d;
            camera.generate({float(x) + 0.5f, float(y) + 0.5f}, &o, &d);
            const Eigen::Vector3f origin(o.x, o.y, o.z), dir(d.x, d.y, d.z);
            // The plane z = 0 and the sphere's closest distance to the ray, with a
            // margin so that pixels on an edge are not judged.
            const float t = -origin.z() / dir.z();
            const Eigen::Vector3f p = origin + t * dir;
            const float edge = std::max(std::abs(p.x()), std::abs(p.y()));
            const Eigen::Vector3f to_centre = centre - origin;
            const float miss = (to_centre - to_centre.dot(dir) * dir).norm();
            if (std::abs(edge - 1) < 0.02f || std::abs(miss - radius) < 0.02f) continue;
            const bool expected = t > 0 && edge < 1 && miss > radius;
            EXPECT_EQ(mask[std::size_t(y * 64 + x)], expected) << x << ", " << y;
            ++checked;
            on_fabric += expected;
            behind_sphere += edge < 1 && miss < radius;
        }
    EXPECT_GT(checked, 3500);
    EXPECT_GT(on_fabric, 500);
    EXPECT_GT(behind_sphere, 100);
}

}  // namespace
}  // namespace loom::render
