// The noise of `loom predict`'s cloth render (issue 21): the default cloth (a plain weave
// at 30 threads per cm, threads 0.9 of their spacing, on scenes/fabric_cylinder.xml's
// cylinder, in the thread BCSDF of scenes/thread_sim3d.json with sigma_a 0.28) rendered
// twice with different seeds; the relative RMS difference of their 8 x 8-pixel block
// means over the blocks wholly on the cloth, over sqrt 2, is the noise of one render.
//
//   build/bench/cloth_noise [--res N] [--spp N] [--density D] [--thickness T]
//       [--pattern P] [--threads T]      (from the repository's root)
//
// Prints the render time of one image, its camera samples per second and its noise.
#include <cmath>
#include <cstdio>
#include <string>

#include <loom/core/parallel.h>
#include <loom/io/schemas/fit_json.h>
#include <loom/predict/cloth_cylinder.h>
#include <loom/predict/predict.h>
#include <loom/render/image_compare.h>
#include <loom/yarn/weave.h>

#include "bench_args.h"

int main(int argc, char** argv) {
    using namespace loom;
    int res = 768, spp = 64, threads = 0;
    double density = 30, thickness = 0.9;
    std::string pattern = "plain";
    bench::parse_flags(argc, argv,
                       "usage: cloth_noise [--res N] [--spp N] [--density D] "
                       "[--thickness T] [--pattern P] [--threads T]\n"
                       "The noise of loom predict's cloth render "
                       "(bench/cloth_noise.cpp).\n",
                       {{"--res", bench::into(res)},
                        {"--spp", bench::into(spp)},
                        {"--density", bench::into(density)},
                        {"--thickness", bench::into(thickness)},
                        {"--pattern", bench::into(pattern)},
                        {"--threads", bench::into(threads)}});
    set_thread_count(threads);
    yarn::WeaveOptions options;
    options.density = {density, density};
    options.thickness = thickness;
    const yarn::Weave weave = yarn::weave(yarn::builtin_draft(pattern), options);
    fiber::ThreadParams<double, 3> thread =
        io::read_thread_file("scenes/thread_sim3d.json");
    thread.sigma_a = Spectrum<double, 3>(0.28);
    const render::Material yarn = predict::thread_material(thread);
    predict::ClothCylinder cylinder;
    cylinder.res = res;
    cylinder.spp = spp;
    const render::Scene scene = predict::cloth_scene(
        cylinder, predict::cylinder_fabric(cylinder, weave.patch, weave.plies), yarn,
        yarn);
    const render::RenderResult a = render::render(scene, {.seed = 1, .progress = false});
    const render::RenderResult b = render::render(scene, {.seed = 2, .progress = false});
    const render::BlockComparison c =
        render::compare_blocks(a.image, b.image, render::fabric_pixels(scene), 8);
    std::printf(
        "%s at %g per cm, thickness %g (%s); %dx%d, %d spp, %d threads: %.2f s per "
        "render, %.3g samples/s, noise %.2f %% over %d blocks of 8x8\n",
        pattern.c_str(), density, thickness,
        weave.relax.converged ? "relaxed" : "NOT relaxed", res, res, spp, thread_count(),
        0.5 * (a.seconds + b.seconds), double(a.samples) / a.seconds,
        100 * c.relative_rms / std::sqrt(2.0), c.blocks);
}
