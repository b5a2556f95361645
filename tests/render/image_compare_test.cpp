#include <cmath>

#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/render/bitmap_text.h>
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
    // Panels of 5 x 3 pixels are too small for a label: none is drawn.
    const Image sheet = difference_sheet(left, right, "photo", "render");
    ASSERT_EQ(sheet.width, 15);
    ASSERT_EQ(sheet.height, 3);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x) {
            EXPECT_EQ(sheet(x, y), left(x, y));
            EXPECT_EQ(sheet(5 + x, y), right(x, y));
            for (int c = 0; c < 3; ++c)
                EXPECT_FLOAT_EQ(sheet(10 + x, y)[c], x == 2 && y == 1 ? 1.0f : 0.0f);
        }
    EXPECT_THROW(difference_sheet(left, ramp(5, 4), "a", "b"), Error);
}

TEST(DifferenceSheet, LabelsEachPanelInItsCornerAndLeavesTheRestAlone) {
    const Image left = ramp(100, 40);
    Image right = left;
    for (auto& p : right.pixels) p *= 0.5f;
    const Image sheet = difference_sheet(left, right, "photo", "render");
    const PixelRect boxes[3] = {label_rect(1, 1, "photo", 1),
                                label_rect(101, 1, "render", 1),
                                label_rect(201, 1, k_difference_label, 1)};
    for (int panel = 0; panel < 3; ++panel) {
        const PixelRect& box = boxes[panel];
        EXPECT_LE(box.x1, (panel + 1) * 100);
        int white = 0;
        for (int y = box.y0; y < box.y1; ++y)
            for (int x = box.x0; x < box.x1; ++x) white += sheet(x, y) == RGB(1);
        EXPECT_GT(white, 10) << "panel " << panel;
        EXPECT_EQ(sheet(box.x0, box.y0), RGB(0));  // the box's margin
    }
    // The first glyph of "photo" is 'p', whose top-left pixel is set two rows down.
    EXPECT_EQ(sheet(1 + 1, 1 + 1 + 2), RGB(1));
    for (int y = 0; y < 40; ++y)
        for (int x = 0; x < 100; ++x) {
            const auto outside = [&](int panel) {
                return !boxes[panel].contains(panel * 100 + x, y);
            };
            if (outside(0)) {
                EXPECT_EQ(sheet(x, y), left(x, y));
            }
            if (outside(1)) {
                EXPECT_EQ(sheet(100 + x, y), right(x, y));
            }
            for (int c = 0; c < 3 && outside(2); ++c)
                EXPECT_FLOAT_EQ(sheet(200 + x, y)[c], 4 * std::abs(left(x, y)[c] * 0.5f));
        }
}

TEST(BitmapText, DrawsTheGlyphsScaledInsideTheirBoxAndNothingElse) {
    Image image(40, 30);
    for (auto& p : image.pixels) p = RGB(0.5f);
    const PixelRect box = draw_label(image, 3, 4, "l1", 2);
    // Two characters of 5 font pixels, 1 between them and 1 of margin around: 13 x 10.
    EXPECT_EQ(box.x0, 3);
    EXPECT_EQ(box.y0, 4);
    EXPECT_EQ(box.x1, 3 + 13 * 2);
    EXPECT_EQ(box.y1, 4 + 10 * 2);
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            if (!box.contains(x, y)) {
                EXPECT_EQ(image(x, y), RGB(0.5f)) << x << ", " << y;
                continue;
            }
            // Font pixel (fx, fy) of the text, each 2 x 2 image pixels.
            const int fx = (x - 3) / 2 - 1, fy = (y - 4) / 2 - 1;
            const int i = fx >= 0 ? fx / k_glyph_advance : -1;
            const bool ink = (i == 0 && glyph_pixel('l', fx, fy))
                             || (i == 1 && glyph_pixel('1', fx - k_glyph_advance, fy));
            EXPECT_EQ(image(x, y), RGB(ink ? 1.0f : 0.0f)) << x << ", " << y;
        }
    // 'l' is a vertical bar in column 2 from row 1 to row 6: image pixels (9..10, 8..9).
    EXPECT_TRUE(glyph_pixel('l', 2, 3));
    EXPECT_EQ(image(3 + 2 * 3, 4 + 2 * 4), RGB(1));
    EXPECT_EQ(image(3 + 2 * 3 + 1, 4 + 2 * 4 + 1), RGB(1));
}

TEST(BitmapText, UpperCaseIsLowerCaseAndUnknownCharactersAreQuestionMarks) {
    for (int gy = 0; gy < k_glyph_height; ++gy)
        for (int gx = 0; gx < k_glyph_width; ++gx) {
            EXPECT_EQ(glyph_pixel('P', gx, gy), glyph_pixel('p', gx, gy));
            EXPECT_EQ(glyph_pixel('~', gx, gy), glyph_pixel('?', gx, gy));
        }
    EXPECT_FALSE(glyph_pixel('a', 5, 0));  // outside the cell
    int set = 0;
    for (int gy = 0; gy < k_glyph_height; ++gy)
        for (int gx = 0; gx < k_glyph_width; ++gx) set += glyph_pixel(' ', gx, gy);
    EXPECT_EQ(set, 0);
}

TEST(BitmapText, PixelsOutsideTheImageAreSkipped) {
    Image image(6, 12);
    for (auto& p : image.pixels) p = RGB(0.5f);
    const PixelRect box = draw_label(image, -4, 2, "x", 1);
    EXPECT_EQ(box.x0, -4);
    EXPECT_EQ(image(0, 2), RGB(0));          // the box's top margin
    EXPECT_EQ(image(0, 2 + 1 + 3), RGB(1));  // font pixel (3, 3) of 'x' is set
    EXPECT_EQ(image(0, 1), RGB(0.5f));       // above the box
    EXPECT_NO_THROW(draw_label(image, 4, 4, "xyz", 3));  // mostly outside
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
