#include <Eigen/Geometry>
#include <cmath>

#include <fmt/format.h>

#include <loom/io/schemas/patch_json.h>

namespace loom::io {

using nlohmann::ordered_json;

namespace {

ordered_json point(double x, double y, double z) {
    return ordered_json::array({x, y, z});
}

}  // namespace

ordered_json patch_to_json(const yarn::Patch& patch,
                           const std::vector<yarn::PliedYarn>& plies,
                           const yarn::RelaxReport& report, const ordered_json& params) {
    ordered_json yarns = ordered_json::array();
    for (std::size_t i = 0; i < patch.yarns.size(); ++i) {
        const yarn::PatchYarn& y = patch.yarns[i];
        ordered_json centerline = ordered_json::array();
        for (const Eigen::Vector3d& q : y.points)
            centerline.push_back(point(q.x(), q.y(), q.z()));
        ordered_json ply_list = ordered_json::array();
        if (i < plies.size())
            for (const yarn::BsplineFit& f : plies[i].plies) {
                ordered_json control = ordered_json::array();
                for (const yarn::Vec3d& c : f.control)
                    control.push_back(point(c.x, c.y, c.z));
                ply_list.push_back({{"radius", plies[i].ply_radius},
                                    {"control_points", control},
                                    {"fit_max_error", f.max_error},
                                    {"fit_rms_error", f.rms_error}});
            }
        yarns.push_back({{"role", y.warp ? "warp" : "weft"},
                         {"thread", y.thread},
                         {"color", {y.color[0], y.color[1], y.color[2]}},
                         {"half_width", y.half_width},
                         {"half_height", y.half_height},
                         {"period", point(y.period.x(), y.period.y(), y.period.z())},
                         {"centerline", centerline},
                         {"helix_radius", i < plies.size() ? plies[i].helix_radius : 0.0},
                         {"helix_width", i < plies.size() ? plies[i].helix_width : 0.0},
                         {"turns", i < plies.size() ? plies[i].turns : 0},
                         {"plies", ply_list}});
    }
    return {
        {"schema", "loom.patch/1"},
        {"units", "mm"},
        {"params", params},
        {"lattice",
         {{"a", point(patch.lattice_a.x(), patch.lattice_a.y(), patch.lattice_a.z())},
          {"b", point(patch.lattice_b.x(), patch.lattice_b.y(), patch.lattice_b.z())}}},
        {"relaxation",
         {{"initial_energy", report.initial_energy},
          {"energy", report.energy},
          {"residual", report.residual},
          {"iterations", report.iterations},
          {"converged", report.converged}}},
        {"yarns", yarns}};
}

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
