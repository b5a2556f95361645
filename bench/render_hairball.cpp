// The render benchmark of issue 7: a procedural hair ball, 4,096 cubic curves of width
// 0.02 on spheres of radius 0.75-1, Chiang fibers, a constant environment of radiance 1,
// 256 x 256 at 64 spp, box filter, Mitsuba max_depth 11 (pbrt's maxdepth 10).
//
//   build/bench/render_hairball [--threads N] [--spp N] [--curves N] [--rr-depth N]
//                               [--out IMAGE.exr|.pfm]
//   build/bench/render_hairball --write-curves FILE [--curves N]
//
// Prints wall time, camera samples per second and the peak resident memory. The second
// form writes the ball as a Mitsuba 3 bsplinecurve text file instead (scenes/hairball).
#include <cstdio>
#include <string>

#include <sys/resource.h>

#include <loom/core/parallel.h>
#include <loom/core/timer.h>
#include <loom/io/formats/image_file.h>
#include <loom/render/path_tracer.h>

#include "bench_args.h"
#include "support/hair_ball.h"

namespace {

double peak_rss_mb() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return double(usage.ru_maxrss) / 1024.0;  // Linux reports KiB
}

}  // namespace

int main(int argc, char** argv) {
    using namespace loom;
    using namespace loom::render;
    int threads = 0, spp = 64, rr_depth = 5;
    HairBallParams ball;
    std::string curves_out, image_out;
    const auto text = [](std::string& v) {
        return [&v](const std::string& s) { v = s; };
    };
    bench::parse_flags(argc, argv,
                       "usage: render_hairball [--threads N] [--spp N] [--curves N] "
                       "[--rr-depth N]\n"
                       "                       [--out IMAGE.exr|.pfm]\n"
                       "       render_hairball --write-curves FILE [--curves N]\n"
                       "The hair-ball render benchmark (bench/render_hairball.cpp).\n",
                       {{"--threads", bench::into(threads)},
                        {"--spp", bench::into(spp)},
                        {"--curves", bench::into(ball.curves)},
                        {"--rr-depth", bench::into(rr_depth)},
                        {"--write-curves", text(curves_out)},
                        {"--out", text(image_out)}});
    if (!curves_out.empty()) {
        const CurveSet set = make_hair_ball(ball);
        std::FILE* f = std::fopen(curves_out.c_str(), "w");
        if (!f) return 2;
        for (std::size_t c = 0; c < set.strand_count(); ++c) {
            for (std::uint32_t i = set.strand_begin[c]; i < set.strand_end(c); ++i)
                std::fprintf(f, "%.7g %.7g %.7g %.7g\n", set.points[i].x, set.points[i].y,
                             set.points[i].z, set.radii[i]);
            std::fprintf(f, "\n");
        }
        return std::fclose(f) == 0 ? 0 : 2;
    }
    set_thread_count(threads);
    Timer timer;
    Scene s;
    s.camera.to_world = Eigen::Matrix4d::Identity();
    s.camera.to_world(0, 0) = -1;  // at (0, 0, 4) looking at the origin, y up
    s.camera.to_world(2, 2) = -1;
    s.camera.to_world(2, 3) = 4;
    s.camera.fov_deg = 40;
    s.camera.width = s.camera.height = 256;
    s.camera.filter = PixelFilter::Box;
    s.spp = spp;
    s.max_depth = 11;
    s.rr_depth = rr_depth;
    fiber::ChiangParams<Float, 3> p;
    p.sigma_a = RGB(0.545f, 0.906f, 1.781f);
    p.eta = 1.55f;
    p.beta_m = p.beta_n = 0.3f;
    p.alpha = 2;
    s.materials.push_back(FiberMaterial{fiber::ChiangBcsdf<Float, 3>(p)});
    s.shapes.push_back({make_hair_ball(ball), 0, RGB(0)});
    s.lights.push_back(ConstantLight{RGB(1)});
    const RenderResult r = loom::render::render(s, {.seed = 1, .progress = false});
    if (!image_out.empty()) io::write_image(image_out, r.image);
    double mean = 0;
    for (const auto& px : r.image.pixels) mean += (px[0] + px[1] + px[2]) / 3;
    mean /= double(r.image.pixels.size());
    std::printf(
        "hair ball 256x256 %d spp, %d threads: render %.2f s (total %.2f s), %.3g "
        "samples/s, peak memory %.1f MB, mean pixel %.4f\n",
        spp, thread_count(), r.seconds, timer.seconds(), double(r.samples) / r.seconds,
        peak_rss_mb(), mean);
}
