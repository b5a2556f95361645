#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/io/formats/text_scan.h>
#include <loom/io/schemas/json_read.h>
#include <loom/io/schemas/patch_json.h>

namespace loom::io {

using nlohmann::ordered_json;

namespace {

ordered_json point(double x, double y, double z) {
    return ordered_json::array({x, y, z});
}

/// The lattice vector \p key ("a" or "b") of a patch file.
Eigen::Vector3d lattice_vector(const nlohmann::json& lattice, const char* key,
                               const std::string& where) {
    const auto v = field<std::array<double, 3>>(lattice, key, where);
    for (double c : v) detail::bounded(c, fmt::format("{} {:g}", key, c), where);
    return {v[0], v[1], v[2]};
}

/// The plies of yarn \p i (document \p yarn) of the patch file \p file.
void read_patch_yarn(const nlohmann::json& yarn, std::size_t i, const std::string& file,
                     PatchFile& out) {
    const std::string where = fmt::format("{}: yarns[{}]", file, i);
    const std::string role = field<std::string>(yarn, "role", where);
    require(role == "warp" || role == "weft",
            fmt::format("role '{}' must be warp or weft", role), where);
    const auto plies = field<std::vector<nlohmann::json>>(yarn, "plies", where);
    for (std::size_t j = 0; j < plies.size(); ++j) {
        const std::string at = fmt::format("{}.plies[{}]", where, j);
        PatchPly ply{
            role == "warp", field<double>(plies[j], "radius", at),
            field<std::vector<std::array<double, 3>>>(plies[j], "control_points", at)};
        require(ply.radius > 0 && std::isfinite(ply.radius),
                fmt::format("radius {} must be > 0", ply.radius), at);
        detail::bounded(ply.radius, fmt::format("radius {:g}", ply.radius), at);
        require(ply.control.size() >= 4, "a ply needs at least 4 control points", at);
        for (std::size_t k = 0; k < ply.control.size(); ++k)
            for (double c : ply.control[k])
                detail::bounded(c, fmt::format("control_points[{}] {:g}", k, c), at);
        out.plies.push_back(std::move(ply));
    }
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

PatchFile read_patch_file(const std::filesystem::path& path) {
    const std::string file = path.string();
    const nlohmann::json doc = read_json_document(path, {"loom.patch/1"});
    const auto lattice = field<nlohmann::json>(doc, "lattice", file);
    PatchFile patch{lattice_vector(lattice, "a", file + ": lattice"),
                    lattice_vector(lattice, "b", file + ": lattice"),
                    {}};
    const auto yarns = field<std::vector<nlohmann::json>>(doc, "yarns", file);
    for (std::size_t i = 0; i < yarns.size(); ++i)
        read_patch_yarn(yarns[i], i, file, patch);
    require(!patch.plies.empty(), "the patch has no plies", file);
    return patch;
}

}  // namespace loom::io
