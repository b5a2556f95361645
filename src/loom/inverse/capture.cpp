#include <cmath>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/inverse/capture.h>
#include <loom/yarn/plies.h>

namespace loom::inverse {

void StraightThread::validate() const {
    auto finite = [](const Point3<double>& p) {
        return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
    };
    require(finite(start) && finite(end) && distance(start, end) > 0,
            "the thread axis needs two distinct finite end points", "thread");
    require(std::isfinite(thread_radius) && thread_radius > 0,
            "the thread radius must be positive", "thread");
    require(plies >= 1 && plies <= 16, "a thread has 1 to 16 plies", "thread");
    require(std::isfinite(ply_radius) && ply_radius >= 0 && ply_radius <= thread_radius,
            "the ply radius must be in [0, thread radius]", "thread");
    require(std::isfinite(pitch) && pitch != 0 && std::abs(pitch) < 1e6,
            "the ply pitch must be finite and non-zero", "thread");
    const double turns = distance(start, end) / std::abs(pitch);
    require(turns <= k_max_thread_turns,
            fmt::format("the plies make {:g} turns (axis length {:g} / pitch {:g}); at "
                        "most {:g} are supported",
                        turns, distance(start, end), std::abs(pitch), k_max_thread_turns),
            "thread");
}

render::CurveSet straight_thread_curves(const StraightThread& t) {
    t.validate();
    const double s = std::sin(Pi / t.plies);
    const double r = t.ply_radius > 0 ? t.ply_radius
                     : t.plies == 1   ? t.thread_radius
                                      : t.thread_radius * s / (1 + s);
    const yarn::Vec3d a(t.start.x, t.start.y, t.start.z), b(t.end.x, t.end.y, t.end.z);
    const yarn::Vec3d axis = b - a;
    // A helper direction not along the axis for the first frame normal.
    const yarn::Vec3d up = std::abs(axis.z) < 0.9 * length(axis) ? yarn::Vec3d(0, 0, 1)
                                                                 : yarn::Vec3d(1, 0, 0);
    const std::vector<yarn::Vec3d> centerline = {a, a + axis * 0.5, b};
    const yarn::VertexFrames frames = yarn::parallel_transport_frames(centerline, up);
    yarn::PlyParams pp;
    pp.count = t.plies;
    pp.radius = t.thread_radius - r;
    pp.pitch = t.pitch;
    pp.ply_radius = r;
    const double turns = length(axis) / std::abs(t.pitch);
    render::CurveSet set;
    for (int k = 0; k < t.plies; ++k) {
        const std::vector<yarn::Vec3d> points =
            yarn::ply_points(centerline, frames, pp, k, 24);
        const int controls =
            std::max(4, std::min(int(points.size()), int(8 * turns) + 4));
        const yarn::BsplineFit fit = yarn::fit_uniform_bspline(points, controls);
        set.strand_begin.push_back(std::uint32_t(set.points.size()));
        for (const yarn::Vec3d& c : fit.control) {
            set.points.push_back({float(c.x), float(c.y), float(c.z)});
            set.radii.push_back(float(r));
        }
    }
    return set;
}

}  // namespace loom::inverse
