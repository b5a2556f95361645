#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/yarn/patch_plies.h>

namespace loom::yarn {

void PlyLayout::validate() const {
    const PlyLayout& layout = *this;
    require(layout.count >= 1 && layout.count <= 16, "plies per yarn must be in [1, 16]",
            "--plies");
    require(std::isfinite(layout.pitch) && std::abs(layout.pitch) < 1e4,
            "ply pitch must be finite", "--ply-pitch");
    require(
        layout.per_turn >= 8 && layout.per_turn <= 1024 && layout.controls_per_turn >= 4
            && layout.controls_per_turn <= layout.per_turn,
        "ply sampling must have 8 to 1024 points and at least 4 control points per turn",
        "plies");
}

std::vector<PliedYarn> ply_patch(const Patch& patch, const PlyLayout& layout) {
    layout.validate();
    std::vector<PliedYarn> out;
    for (const PatchYarn& y : patch.yarns) {
        std::vector<Vec3d> points;
        for (const Eigen::Vector3d& q : y.points)
            points.emplace_back(q.x(), q.y(), q.z());
        const Vec3d period(y.period.x(), y.period.y(), y.period.z());
        PliedYarn plied;
        const double s = std::sin(Pi / layout.count);
        plied.ply_radius =
            layout.count == 1 ? y.half_height : y.half_height * s / (1 + s);
        plied.helix_radius = y.half_height - plied.ply_radius;
        plied.helix_width = layout.count == 1 ? 0 : y.half_width - plied.ply_radius;
        PlyParams pp;
        pp.count = layout.count;
        pp.radius = plied.helix_radius;
        pp.aspect = plied.helix_radius > 0 ? plied.helix_width / plied.helix_radius : 1.0;
        pp.pitch = layout.pitch != 0 ? layout.pitch : 8 * y.half_width;
        pp.ply_radius = plied.ply_radius;
        VertexFrames frames = periodic_frames(points, period, Vec3d(0, 0, 1));
        for (int k = 0; k < layout.count; ++k) {
            std::vector<Vec3d> ply = periodic_ply_points(points, period, frames, pp, k,
                                                         layout.per_turn, &plied.turns);
            const int controls = std::max(
                4, std::min(int(ply.size()), plied.turns * layout.controls_per_turn));
            plied.plies.push_back(fit_periodic_bspline(ply, period, controls));
        }
        out.push_back(std::move(plied));
    }
    return out;
}

double sharpest_ply_turn(const std::vector<PliedYarn>& plies, int per_segment) {
    require(per_segment >= 1 && per_segment <= 64,
            "ply samples per segment must be in [1, 64]", "plies");
    double sharpest = 0;
    for (const PliedYarn& yarn : plies)
        for (const BsplineFit& ply : yarn.plies) {
            const int samples = (int(ply.control.size()) - 3) * per_segment;
            Vec3d before = eval_uniform_bspline(ply.control, 0), chord_before{};
            for (int i = 1; i <= samples; ++i) {
                const Vec3d at =
                    eval_uniform_bspline(ply.control, double(i) / per_segment);
                const Vec3d chord = at - before;
                if (i > 1) {
                    const double lengths = length(chord) * length(chord_before);
                    if (lengths > 0)
                        sharpest =
                            std::max(sharpest,
                                     std::acos(std::clamp(
                                         dot(chord, chord_before) / lengths, -1.0, 1.0)));
                }
                before = at;
                chord_before = chord;
            }
        }
    return sharpest;
}

}  // namespace loom::yarn
