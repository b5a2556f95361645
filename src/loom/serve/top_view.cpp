#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <loom/serve/top_view.h>

namespace loom::serve {

render::Image top_view(const yarn::Patch& patch, int size) {
    const double width = 2 * std::abs(patch.lattice_a.x());
    const double height = 2 * std::abs(patch.lattice_b.y());
    const double scale = size / std::max(width, height);  // pixels per mm
    const int w = std::max(1, int(std::lround(width * scale)));
    const int h = std::max(1, int(std::lround(height * scale)));
    render::Image image(w, h);
    for (auto& p : image.pixels) p = Spectrum<float, 3>(0.08f);
    std::vector<double> top(image.pixels.size(),
                            -std::numeric_limits<double>::infinity());

    double z_lo = std::numeric_limits<double>::infinity(), z_hi = -z_lo;
    for (const yarn::PatchYarn& y : patch.yarns)
        for (const Eigen::Vector3d& p : y.points) {
            z_lo = std::min(z_lo, p.z());
            z_hi = std::max(z_hi, p.z());
        }
    const double z_span = std::max(z_hi - z_lo, 1e-9);

    // A disc of the yarn's half width at (x, y) of height z, in every copy of the patch
    // that reaches the image.
    using Pixel = Spectrum<float, 3>;
    const auto stamp = [&](const Eigen::Vector3d& p, double radius, const Pixel& base) {
        const auto shade = float(0.45 + 0.55 * (p.z() - z_lo) / z_span);
        const int r = int(std::ceil(radius * scale));
        const int cx = int(std::floor(p.x() * scale)),
                  cy = int(std::floor(p.y() * scale));
        for (int py = cy - r; py <= cy + r; ++py)
            for (int px = cx - r; px <= cx + r; ++px) {
                if (px < 0 || py < 0 || px >= w || py >= h) continue;
                const double dx = (px + 0.5) / scale - p.x(),
                             dy = (py + 0.5) / scale - p.y();
                if (dx * dx + dy * dy > radius * radius) continue;
                // Image rows top first: y up the cloth is up the image.
                const std::size_t i =
                    std::size_t(h - 1 - py) * std::size_t(w) + std::size_t(px);
                if (p.z() <= top[i]) continue;
                top[i] = p.z();
                image.pixels[i] = base * shade;
            }
    };
    const double step = 0.5 / scale;  // half a pixel between stamps
    for (int ty = -1; ty <= 2; ++ty)
        for (int tx = -1; tx <= 2; ++tx) {
            const Eigen::Vector3d shift = tx * patch.lattice_a + ty * patch.lattice_b;
            for (const yarn::PatchYarn& y : patch.yarns) {
                const Pixel family =
                    y.warp ? Pixel(0.55f, 0.7f, 1.0f) : Pixel(1.0f, 0.72f, 0.4f);
                const Pixel base =
                    family
                    * Pixel(float(y.color[0]), float(y.color[1]), float(y.color[2]));
                const std::size_t n = y.points.size();
                for (std::size_t k = 0; k < n; ++k) {
                    const Eigen::Vector3d a = y.points[k] + shift;
                    const Eigen::Vector3d b =
                        (k + 1 < n ? y.points[k + 1] : y.points[0] + y.period) + shift;
                    const int steps = std::max(1, int(std::ceil((b - a).norm() / step)));
                    for (int s = 0; s < steps; ++s)
                        stamp(a + (b - a) * (double(s) / steps), y.half_width, base);
                }
            }
        }
    return image;
}

}  // namespace loom::serve
