#include <Eigen/Geometry>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include <fmt/format.h>

#include <loom/io/formats/patch_export.h>
#include <loom/math/scalar.h>

namespace loom::io {

std::string mitsuba_curves(const std::vector<yarn::PliedYarn>& plies) {
    std::string text;
    for (const yarn::PliedYarn& y : plies)
        for (const yarn::BsplineFit& f : y.plies) {
            for (const yarn::Vec3d& c : f.control)
                text += fmt::format("{:.9g} {:.9g} {:.9g} {:.9g}\n", c.x, c.y, c.z,
                                    y.ply_radius);
            text += "\n";
        }
    return text;
}

std::string tube_obj(const yarn::Patch& patch, int sides) {
    std::string text = "# Loom patch preview: one tube per yarn centerline (mm)\n";
    long base = 1;
    for (std::size_t i = 0; i < patch.yarns.size(); ++i) {
        const yarn::PatchYarn& y = patch.yarns[i];
        text += fmt::format("g {}_{}\n", y.warp ? "warp" : "weft", y.thread);
        const std::size_t n = y.points.size();
        // Rings at every node and at the first node's copy one period on.
        for (std::size_t k = 0; k <= n; ++k) {
            Eigen::Vector3d q = k < n ? y.points[k] : y.points[0] + y.period;
            Eigen::Vector3d next =
                k + 1 < n ? y.points[k + 1] : y.points[(k + 1) % n] + y.period;
            Eigen::Vector3d prev = k > 0 ? y.points[k - 1] : y.points[n - 1] - y.period;
            if (k == n) prev = y.points[n - 1];
            Eigen::Vector3d t = (next - prev).normalized();
            Eigen::Vector3d u = t.cross(Eigen::Vector3d::UnitZ());
            if (u.norm() < 1e-6) u = t.cross(Eigen::Vector3d::UnitX());
            u.normalize();
            Eigen::Vector3d v = t.cross(u);
            for (int s = 0; s < sides; ++s) {
                double a = 2 * Pi * s / sides;
                Eigen::Vector3d r =
                    q + y.half_width * std::cos(a) * u + y.half_height * std::sin(a) * v;
                text += fmt::format("v {:.6g} {:.6g} {:.6g}\n", r.x(), r.y(), r.z());
            }
        }
        for (std::size_t k = 0; k < n; ++k)
            for (int s = 0; s < sides; ++s) {
                long a = base + long(k) * sides + s,
                     b = base + long(k) * sides + (s + 1) % sides;
                text += fmt::format("f {} {} {} {}\n", a, b, b + sides, a + sides);
            }
        base += long(n + 1) * sides;
    }
    return text;
}

}  // namespace loom::io
