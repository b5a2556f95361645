// loom predict: photographs of a thread -> its thread BCSDF (inversion) -> the predicted
// look of a fabric woven from it, wrapped around a cylinder.

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <loom/core/atomic_file.h>
#include <loom/core/error.h>
#include <loom/core/interrupt.h>
#include <loom/core/timer.h>
#include <loom/inverse/invert.h>
#include <loom/inverse/synthetic.h>
#include <loom/io/capture_file.h>
#include <loom/io/fit_json.h>
#include <loom/io/image_file.h>
#include <loom/io/patch_files.h>
#include <loom/io/scene_build.h>
#include <loom/io/scene_xml.h>
#include <loom/render/camera.h>
#include <loom/render/path_tracer.h>
#include <loom/yarn/relax.h>

#include "commands.h"
#include "inversion_outputs.h"

namespace loom::app {

namespace {

namespace fs = std::filesystem;

struct PredictArgs {
    std::string capture, out = "out/predict", pattern = "plain", synthesize;
    int spp = 64, res = 256, photo_size = 128;
    bool chiang = false;
};

fs::path scenes_dir() {
    return fs::path(LOOM_SOURCE_DIR) / "scenes";
}

/// \brief A synthetic capture of a 2-ply thread (inverse/synthetic.h): six training
/// views in capture.json and two held-out views in heldout.json, rendered with the path
/// tracer (all bounces). Its plies scatter by the thread BCSDF of
/// scenes/thread_sim3d.json, dyed (truth.json), or with \p chiang by Chiang's fiber model
/// (the check that a thread BCSDF inverted from photos of Chiang fibers reproduces them).
void synthesize(const fs::path& dir, int size, bool chiang) {
    fiber::ThreadParams<double, 3> truth =
        io::read_thread_file(scenes_dir() / "thread_sim3d.json");
    truth.sigma_a = Spectrum<double, 3>(0.15, 0.6, 1.4);
    fiber::ChiangParams<Float, 3> fiber_params;
    fiber_params.sigma_a = RGB(0.2f, 0.5f, 1.0f);
    const render::Material material =
        chiang ? render::FiberMaterial{fiber::ChiangBcsdf<Float, 3>(fiber_params)}
               : render::FiberMaterial{
                   fiber::ThreadBcsdf<Float, 3>(fiber::cast_params<Float>(truth))};
    for (const bool held_out : {false, true}) {
        inverse::Capture c = inverse::synthetic_capture(size, held_out);
        render_photos(c, material, 256, held_out ? 100 : 0);
        const fs::path file = dir / (held_out ? "heldout.json" : "capture.json");
        io::write_capture_file(file, c, inverse::synthetic_thread());
        spdlog::info("wrote {} photos to {}", c.photos.size(), file.string());
    }
    if (!chiang)  // a thread BCSDF: the parameters an inversion should find
        write_file_atomic(
            dir / "truth.json",
            io::thread_to_json(truth, {{"note", "the thread the photos show"}}).dump(2)
                + "\n");
}

/// Writes photo | render | difference sheets into \p dir; each photo's relative RMS
/// error by name.
nlohmann::ordered_json photo_errors(const inverse::Capture& capture,
                                    const fiber::ThreadParams<double, 3>& params,
                                    const fs::path& dir) {
    const std::vector<double> errors = write_inversion_sheets(capture, params, dir);
    nlohmann::ordered_json out;
    for (std::size_t k = 0; k < errors.size(); ++k)
        out[capture.photos[k].name] = errors[k];
    return out;
}

void run(const PredictArgs& a) {
    if (!a.synthesize.empty()) {
        require(a.photo_size >= 16 && a.photo_size <= 2048,
                "--photo-size must be in [16, 2048]", "command line");
        return synthesize(a.synthesize, a.photo_size, a.chiang);
    }
    require(a.spp >= 1 && a.spp <= 65536 && a.res >= 16 && a.res <= 4096,
            "--spp must be in [1, 65536] and --res in [16, 4096]", "command line");
    const fs::path capture_path = a.capture.empty()
                                      ? scenes_dir() / "capture" / "capture.json"
                                      : fs::path(a.capture);
    const fs::path out(a.out);
    fs::create_directories(out);
    Timer total;
    nlohmann::ordered_json report = {{"capture", capture_path.string()},
                                     {"pattern", a.pattern}};

    // 1. Invert the thread from its photos.
    const inverse::Capture capture = io::read_capture_file(capture_path);
    inverse::InvertOptions options;
    InterruptGuard interrupt;
    options.stop = &interrupt.flag();
    options.progress = [](const inverse::InvertStep& step) {
        if (step.refinement || step.iteration % 50 == 0)
            spdlog::info("invert: stage {} {} {}: loss {:.5g}", step.stage + 1,
                         step.refinement ? "refinement" : "iteration", step.iteration,
                         step.loss);
    };
    Timer timer;
    const inverse::InvertResult r = inverse::invert(capture, options);
    if (!r.complete) throw Interrupted{};
    const fs::path thread_file = out / "thread.json";
    write_file_atomic(
        thread_file, io::thread_to_json(
                         r.params, {{"capture", capture_path.string()}, {"loss", r.loss}})
                             .dump(2)
                         + "\n");
    const double invert_seconds = timer.seconds();
    write_loss_plot(r.losses, out / "loss.png");
    report["inversion"] = {{"loss", r.loss},
                           {"iterations", r.iterations},
                           {"seconds", invert_seconds},
                           {"relative_rms_error_per_photo",
                            photo_errors(capture, r.params, out / "sheets")}};
    spdlog::info(
        "inverted in {:.1f} s (loss {:.4g}): {}; photo | render | difference in {}",
        invert_seconds, r.loss, thread_file.string(), (out / "sheets").string());
    // Views kept out of the inversion (heldout.json beside the capture), and for a
    // synthetic capture the thread its photos were rendered from (truth.json).
    const fs::path held_out_path = capture_path.parent_path() / "heldout.json",
                   truth_path = capture_path.parent_path() / "truth.json";
    if (fs::exists(held_out_path)) {
        const inverse::Capture held_out = io::read_capture_file(held_out_path);
        nlohmann::ordered_json h = {{"capture", held_out_path.string()},
                                    {"relative_rms_error_per_photo",
                                     photo_errors(held_out, r.params, out / "sheets")}};
        if (fs::exists(truth_path)) {
            const fiber::ThreadParams<double, 3> truth = io::read_thread_file(truth_path);
            for (const inverse::Photo& p : held_out.photos) {
                const double d =
                    inverse::appearance_difference(held_out, p, r.params, truth, 256, 77);
                h["appearance_difference_from_truth"][p.name] = d;
                spdlog::info("held-out view {}: {:.2f} % from the true thread's look",
                             p.name, 100 * d);
            }
        }
        report["held_out"] = h;
    }

    // 2. Weave the fabric.
    timer.restart();
    const yarn::WeaveDraft full = yarn::builtin_draft(a.pattern);
    const yarn::WeaveDraft draft = yarn::crop(full, yarn::minimal_repeat(full));
    yarn::PatchLayout layout;
    layout.flatness = 0.6;
    yarn::Patch patch = yarn::initial_patch(draft, layout);
    const yarn::RelaxReport relaxed = yarn::relax(patch, yarn::RelaxParams{});
    const std::vector<yarn::PliedYarn> plies = yarn::ply_patch(patch, yarn::PlyLayout{});
    const fs::path patch_file = out / "patch.json";
    write_file_atomic(
        patch_file,
        io::patch_to_json(patch, plies, relaxed, {{"pattern", a.pattern}}).dump() + "\n");
    report["weave"] = {{"patch", patch_file.string()}, {"seconds", timer.seconds()}};

    // 3. Render it on a cylinder (scenes/fabric_cylinder.xml: radius 30, height 80).
    timer.restart();
    const double circumference = 2 * Pi * 30, height = 80;
    const std::string sigma = fmt::format("{}, {}, {}", r.params.sigma_a[0],
                                          r.params.sigma_a[1], r.params.sigma_a[2]);
    const io::SceneDefines defines = {
        {"patch", fs::absolute(patch_file).string()},
        {"thread", fs::absolute(thread_file).string()},
        {"patch_u", fmt::format("{}", patch.lattice_a.x() / circumference)},
        {"patch_v", fmt::format("{}", patch.lattice_b.y() / height)},
        {"warp_sigma", sigma},
        {"weft_sigma", sigma},
        {"spp", std::to_string(a.spp)},
        {"res", std::to_string(a.res)}};
    const render::Scene scene =
        io::load_scene(scenes_dir() / "fabric_cylinder.xml", defines);
    const render::RenderResult img =
        render::render(scene, {.seed = 1, .stop = &interrupt.flag()});
    io::write_image(out / "cloth.exr", img.image);
    io::write_image(out / "cloth.png", img.image);
    if (img.tiles_done < img.tiles) throw Interrupted{};
    report["render"] = {{"image", (out / "cloth.exr").string()},
                        {"spp", a.spp},
                        {"seconds", timer.seconds()}};
    report["thread"] = io::thread_to_json(r.params, {});
    report["seconds"] = total.seconds();
    write_file_atomic(out / "report.json", report.dump(2) + "\n");
    spdlog::info("predicted {} in {:.1f} s: {}", a.pattern, total.seconds(),
                 (out / "cloth.png").string());
}

}  // namespace

void add_predict_command(CLI::App& app) {
    auto a = std::make_shared<PredictArgs>();
    CLI::App* cmd = app.add_subcommand(
        "predict",
        "Thread photographs -> thread BCSDF -> a woven fabric's predicted look");
    cmd->add_option("capture", a->capture,
                    "Capture (loom.capture/1); default: scenes/capture/capture.json");
    cmd->add_option("--out", a->out, "Output directory")->capture_default_str();
    cmd->add_option("--pattern", a->pattern, "Weave: plain, twill:2/1, satin:5, ...")
        ->capture_default_str();
    cmd->add_option("--spp", a->spp, "Samples per pixel of the fabric render")
        ->capture_default_str();
    cmd->add_option("--res", a->res, "Fabric render size in pixels")
        ->capture_default_str();
    cmd->add_option(
        "--synthesize", a->synthesize,
        "Instead: write a synthetic capture (6 training, 2 held-out photos) here");
    cmd->add_option("--photo-size", a->photo_size, "With --synthesize: the photos' size")
        ->capture_default_str();
    cmd->add_flag(
        "--chiang", a->chiang,
        "With --synthesize: plies of Chiang fibers instead of the thread BCSDF");
    cmd->callback([a] { run(*a); });
}

}  // namespace loom::app
