// The two-scale benchmark of issue 8: a plain-weave cloth N patches wide (the paper's
// 6 x 6-yarn patch, 6 mm square) under a constant sky, rendered two-scale (one stored
// patch on a two-triangle mesh) or by brute force (the patch tiled N x N as curves), at
// equal spp. One configuration per process, so that the peak memory is its own:
//
//   build/bench/render_fabric --mode two-scale|brute --width N [--spp S] [--threads T]
//
// Prints the build and render times, time per camera sample and the peak resident memory.
#include <Eigen/Geometry>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <sys/resource.h>

#include <loom/core/parallel.h>
#include <loom/core/timer.h>
#include <loom/render/camera.h>
#include <loom/render/path_tracer.h>
#include <loom/yarn/relax.h>

#include "bench_args.h"

namespace {

double peak_rss_mb() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return double(usage.ru_maxrss) / 1024.0;
}

}  // namespace

int main(int argc, char** argv) {
    using namespace loom;
    using namespace loom::render;
    std::string mode = "two-scale";
    int width = 10, spp = 16, threads = 0;
    bench::parse_flags(argc, argv,
                       "usage: render_fabric --mode two-scale|brute --width N [--spp S] "
                       "[--threads T]\n"
                       "A plain-weave cloth N patches wide, two-scale or brute force "
                       "(bench/render_fabric.cpp).\n",
                       {{"--mode",
                         [&](const std::string& s) {
                             if (s != "two-scale" && s != "brute")
                                 throw std::invalid_argument(s);
                             mode = s;
                         }},
                        {"--width", bench::into(width)},
                        {"--spp", bench::into(spp)},
                        {"--threads", bench::into(threads)}});
    set_thread_count(threads);
    Timer timer;
    yarn::PatchLayout layout;
    layout.ends = layout.picks = 6;
    yarn::Patch patch = yarn::initial_patch(yarn::builtin_draft("plain"), layout);
    yarn::relax(patch, yarn::RelaxParams{});
    FabricDesc f = fabric_from_patch(patch, yarn::ply_patch(patch, yarn::PlyLayout{}));

    Scene s;
    fiber::ChiangParams<Float, 3> p;
    p.sigma_a = RGB(0.3f, 0.9f, 1.6f);
    p.beta_m = 0.2f;
    p.beta_n = 0.5f;
    s.materials.push_back(FiberMaterial{fiber::ChiangBcsdf<Float, 3>(p)});
    s.lights.push_back(ConstantLight{RGB(1)});
    const float w = float(width) * f.ax, h = float(width) * f.by;
    if (mode == "two-scale") {
        const MicroPatch stored(f);
        std::printf(
            "stored patch: %zu strands, %zu control points, %zu bytes of curves, "
            "%zu bytes in Embree\n",
            f.warp.strand_count() + f.weft.strand_count(),
            f.warp.points.size() + f.weft.points.size(), stored.curve_bytes(),
            stored.embree_bytes());
        TriangleMesh m;
        m.positions = {{0, 0, 0}, {w, 0, 0}, {w, h, 0}, {0, h, 0}};
        m.uvs = {
            {0, 0}, {float(width), 0}, {float(width), float(width)}, {0, float(width)}};
        m.triangles = {{0, 1, 2}, {0, 2, 3}};
        s.shapes.push_back({m, 0, RGB(0), 0});
        s.fabrics.push_back(f);
    } else {
        s.shapes.push_back({tiled(f.warp, f, width, width), 0, RGB(0)});
        s.shapes.push_back({tiled(f.weft, f, width, width), 0, RGB(0)});
    }
    // From 45 degrees above, the cloth filling the view.
    const Eigen::Vector3d target(w / 2, h / 2, 0);
    s.camera.to_world =
        look_at(target + Eigen::Vector3d(0, -0.6 * w, 0.6 * w), target, {0, 0, 1});
    s.camera.fov_deg = 40;
    s.camera.width = s.camera.height = 128;
    s.spp = spp;
    s.max_depth = 32;
    const double setup = timer.seconds();
    const RenderResult r = loom::render::render(s, {.seed = 1, .progress = false});
    double mean = 0;
    for (const auto& px : r.image.pixels) mean += (px[0] + px[1] + px[2]) / 3;
    mean /= double(r.image.pixels.size());
    std::printf(
        "%s, cloth %d patches wide, 128x128 %d spp, %d threads: setup %.2f s, render "
        "%.2f "
        "s, %.3g us per sample, peak memory %.1f MB, mean pixel %.4f\n",
        mode.c_str(), width, spp, thread_count(), setup, r.seconds,
        1e6 * r.seconds / double(r.samples), peak_rss_mb(), mean);
}
