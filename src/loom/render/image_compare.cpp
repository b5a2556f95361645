#include <algorithm>
#include <cmath>

#include <loom/core/error.h>
#include <loom/render/accel.h>
#include <loom/render/bitmap_text.h>
#include <loom/render/camera.h>
#include <loom/render/image_compare.h>

namespace loom::render {

std::vector<bool> fabric_pixels(const Scene& scene) {
    const Accel accel(scene);
    const Camera camera(scene.camera);
    const int w = scene.camera.width, h = scene.camera.height;
    std::vector<bool> mask(std::size_t(w) * std::size_t(h));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            Point3f o;
            Vec3f d;
            camera.generate({float(x) + 0.5f, float(y) + 0.5f}, &o, &d);
            const std::optional<Hit> hit = accel.intersect(o, d, 0, float(Infinity));
            mask[std::size_t(y) * std::size_t(w) + std::size_t(x)] =
                hit && scene.shapes[std::size_t(hit->shape)].fabric >= 0;
        }
    return mask;
}

BlockComparison compare_blocks(const Image& image, const Image& reference,
                               const std::vector<bool>& mask, int block) {
    require(image.width == reference.width && image.height == reference.height,
            "the images to compare differ in size", "compare_blocks");
    require(mask.size() == reference.pixels.size(),
            "the mask differs in size from the images", "compare_blocks");
    require(block >= 1, "a block needs at least one pixel", "compare_blocks");
    const int w = image.width;
    double squared_error = 0, squared_reference = 0;
    Spectrum<double, 3> sum_image(0), sum_reference(0);
    BlockComparison out;
    for (int by = 0; by + block <= image.height; by += block)
        for (int bx = 0; bx + block <= w; bx += block) {
            Spectrum<double, 3> a(0), b(0);
            bool inside = true;
            for (int y = by; y < by + block && inside; ++y)
                for (int x = bx; x < bx + block; ++x) {
                    if (!mask[std::size_t(y) * std::size_t(w) + std::size_t(x)]) {
                        inside = false;
                        break;
                    }
                    for (int c = 0; c < 3; ++c) {
                        a[c] += double(image(x, y)[c]);
                        b[c] += double(reference(x, y)[c]);
                    }
                }
            if (!inside) continue;
            ++out.blocks;
            for (int c = 0; c < 3; ++c) {
                squared_error += (a[c] - b[c]) * (a[c] - b[c]);
                squared_reference += b[c] * b[c];
            }
            sum_image += a;
            sum_reference += b;
        }
    for (int c = 0; c < 3; ++c)
        if (sum_reference[c] > 0)
            out.mean_ratio[c] = float(sum_image[c] / sum_reference[c]);
    if (squared_reference > 0)
        out.relative_rms = std::sqrt(squared_error / squared_reference);
    return out;
}

Image difference_sheet(const Image& left, const Image& right, std::string_view left_label,
                       std::string_view right_label) {
    require(left.width == right.width && left.height == right.height,
            "the images of a difference sheet differ in size", "difference_sheet");
    const int w = left.width, h = left.height;
    Image sheet(3 * w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            sheet(x, y) = left(x, y);
            sheet(w + x, y) = right(x, y);
            for (int c = 0; c < 3; ++c)
                sheet(2 * w + x, y)[c] = 4 * std::abs(left(x, y)[c] - right(x, y)[c]);
        }
    // Each panel's label in its top-left corner, a font pixel per image pixel up to
    // 128 px panels and larger in larger ones, if it fits in the panel at all.
    const std::string_view labels[3] = {left_label, right_label, k_difference_label};
    for (int panel = 0; panel < 3; ++panel) {
        for (int scale = std::max(1, std::min(w, h) / 128); scale >= 1; --scale) {
            const int x = panel * w + scale, y = scale;
            const PixelRect box = label_rect(x, y, labels[panel], scale);
            if (box.x1 > (panel + 1) * w || box.y1 > h) continue;
            draw_label(sheet, x, y, labels[panel], scale);
            break;
        }
    }
    return sheet;
}

}  // namespace loom::render
