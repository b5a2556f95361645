// loom predict: photographs of a thread -> its thread BCSDF (inversion) -> the predicted
// look of a fabric woven from it, wrapped around a cylinder.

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
#include <loom/io/scene/yarn_bsdfs.h>
#include <loom/io/schemas/capture_json.h>
#include <loom/io/schemas/fiber_json.h>
#include <loom/io/schemas/fit_json.h>
#include <loom/io/schemas/patch_json.h>
#include <loom/predict/predict.h>

#include "arguments.h"
#include "cloth_outputs.h"
#include "commands.h"
#include "inversion_outputs.h"

namespace loom::app {

namespace {

namespace fs = std::filesystem;

struct PredictArgs {
    std::string capture, out = "out/predict", pattern = "plain", synthesize,
                         reference_yarns, density = "30";
    double thickness = 0.9;
    int spp = 112, res = 768, photo_size = 128;
    bool chiang = false;
    ModelArgs model;
};

fs::path scenes_dir() {
    return fs::path(LOOM_SOURCE_DIR) / "scenes";
}

/// The comment heading a synthetic capture's truth_yarns.xml.
constexpr const char* k_truth_yarns_comment =
    "The yarns this capture's photos show: loom predict weaves them too, beside\n"
    "     the predicted cloth (scenes/fabric_cylinder.xml -D yarns=truth_yarns.xml).";

/// \brief A synthetic capture of a 2-ply thread (inverse/synthetic.h): six training
/// views in capture.json and two held-out views in heldout.json, rendered with the path
/// tracer (all bounces). Its plies scatter by the thread BCSDF of
/// scenes/thread_sim3d.json, dyed (truth.json), or with \p chiang by Chiang's fiber model
/// (the check that a thread BCSDF inverted from photos of Chiang fibers reproduces them);
/// truth_yarns.xml gives those plies to the cloth.
void synthesize(const fs::path& dir, int size, bool chiang) {
    fiber::ThreadParams<double, 3> truth =
        io::read_thread_file(scenes_dir() / "thread_sim3d.json");
    truth.sigma_a = Spectrum<double, 3>(0.15, 0.6, 1.4);
    fiber::ChiangParams<Float, 3> fiber_params;
    fiber_params.sigma_a = RGB(0.2f, 0.5f, 1.0f);
    const render::Material material =
        chiang ? render::FiberMaterial{fiber::ChiangBcsdf<Float, 3>(fiber_params)}
               : predict::thread_material(truth);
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
    write_file_atomic(dir / "truth_yarns.xml",
                      chiang ? io::yarn_bsdfs_xml(fiber_params, k_truth_yarns_comment)
                             : io::yarn_bsdfs_xml("truth.json", k_truth_yarns_comment));
}

/// Writes photo | render | difference sheets into \p dir; each photo's relative RMS
/// error by name.
nlohmann::ordered_json photo_errors(const inverse::Capture& capture,
                                    const inverse::FiberParams& params,
                                    const fs::path& dir) {
    const std::vector<double> errors = write_inversion_sheets(capture, params, dir);
    nlohmann::ordered_json out;
    for (std::size_t k = 0; k < errors.size(); ++k)
        out[capture.photos[k].name] = errors[k];
    return out;
}

/// \brief The artefacts of the inversion into \p out: thread.json, the loss plot, the
/// photo sheets; and into \p report the inversion's numbers, those of the views held out
/// (\p held_out, if any) and, for a synthetic capture, how far their look is from the
/// thread the photos were rendered from (truth.json beside the capture).
void write_inversion(const inverse::Capture& capture, const fs::path& capture_path,
                     const inverse::Capture* held_out, const fs::path& held_out_path,
                     const predict::Prediction& p, const fs::path& out,
                     nlohmann::ordered_json& report) {
    const inverse::ModelFit& best = p.inversion.best();
    const fs::path thread_file = out / "thread.json";
    write_file_atomic(thread_file,
                      io::fiber_to_json(best.params, {{"capture", capture_path.string()},
                                                      {"loss", best.loss}})
                              .dump(2)
                          + "\n");
    write_loss_plot(best.losses, out / "loss.png");
    report["inversion"] = inversion_report(p.inversion);
    report["inversion"]["seconds"] = p.invert_seconds;
    report["inversion"]["relative_rms_error_per_photo"] =
        photo_errors(capture, best.params, out / "sheets");
    log_inversion(p.inversion);
    spdlog::info("inverted in {:.1f} s: {}; photo | render | difference in {}",
                 p.invert_seconds, thread_file.string(), (out / "sheets").string());
    const fs::path truth_path = capture_path.parent_path() / "truth.json";
    std::error_code ec;  // an unreadable place holds no truth
    if (held_out) {
        nlohmann::ordered_json h = {
            {"capture", held_out_path.string()},
            {"relative_rms_error_per_photo",
             photo_errors(*held_out, best.params, out / "sheets")}};
        const auto* thread = std::get_if<fiber::ThreadParams<double, 3>>(&best.params);
        if (thread && fs::exists(truth_path, ec)) {
            const fiber::ThreadParams<double, 3> truth = io::read_thread_file(truth_path);
            for (const inverse::Photo& photo : held_out->photos) {
                const double d = inverse::appearance_difference(*held_out, photo, *thread,
                                                                truth, 256, 77);
                h["appearance_difference_from_truth"][photo.name] = d;
                spdlog::info("held-out view {}: {:.2f} % from the true thread's look",
                             photo.name, 100 * d);
            }
        }
        report["held_out"] = h;
    }
    report["thread"] = io::fiber_to_json(best.params, {});
}

void run(const PredictArgs& a) {
    std::error_code ec;  // files beside the capture that cannot be looked up are absent
    require(a.spp >= 1 && a.spp <= 65536 && a.res >= 16 && a.res <= 4096,
            "--spp must be in [1, 65536] and --res in [16, 4096]", "command line");
    require(a.photo_size >= 16 && a.photo_size <= 2048,
            "--photo-size must be in [16, 2048]", "command line");
    if (!a.synthesize.empty()) {
        make_output_directory(a.synthesize);
        return synthesize(a.synthesize, a.photo_size, a.chiang);
    }
    const fs::path capture_path = a.capture.empty()
                                      ? scenes_dir() / "capture" / "capture.json"
                                      : fs::path(a.capture);
    predict::PredictOptions options;
    options.pattern = a.pattern;
    options.density = parse_density(a.density);
    options.thickness = a.thickness;
    options.cylinder.res = a.res;
    options.cylinder.spp = a.spp;
    // The yarns the photos really show, to weave beside the predicted ones: the option's,
    // or truth_yarns.xml beside a synthetic capture. Read here, not after inverting.
    fs::path reference_yarns = a.reference_yarns;
    if (reference_yarns.empty()
        && fs::exists(capture_path.parent_path() / "truth_yarns.xml", ec))
        reference_yarns = capture_path.parent_path() / "truth_yarns.xml";
    if (!reference_yarns.empty()) {
        require(fs::is_regular_file(reference_yarns, ec),
                fmt::format("--reference-yarns: no file '{}'", reference_yarns.string()),
                "command line");
        reference_yarns = fs::absolute(reference_yarns);
        options.reference_yarns = io::read_yarn_bsdfs(reference_yarns);
    }
    const fs::path out(a.out);
    make_output_directory(out);
    Timer total;
    nlohmann::ordered_json report = {
        {"capture", capture_path.string()},
        {"pattern", a.pattern},
        {"density_per_cm", {options.density.ends, options.density.picks}},
        {"thickness", a.thickness}};
    const inverse::Capture capture = io::read_capture_file(capture_path);
    // The views held out: the option's, or heldout.json beside the capture.
    ModelArgs model = a.model;
    if (model.heldout.empty()
        && fs::exists(capture_path.parent_path() / "heldout.json", ec))
        model.heldout = (capture_path.parent_path() / "heldout.json").string();
    inverse::Capture held_out;
    apply_model_options(model, options.invert, held_out);
    InterruptGuard interrupt;
    options.invert.stop = &interrupt.flag();
    options.invert.progress = [](const inverse::InvertStep& step) {
        if (step.refinement || step.iteration % 50 == 0)
            spdlog::info("invert {}: stage {} {} {}: loss {:.5g}", step.model,
                         step.stage + 1,
                         step.validation   ? "validation refit"
                         : step.refinement ? "refinement"
                                           : "iteration",
                         step.iteration, step.loss);
    };
    // The report so far after every step, so that an interrupted run keeps it.
    const auto save_report = [&] {
        report["seconds"] = total.seconds();
        write_file_atomic(out / "report.json", report.dump(2) + "\n");
    };
    const auto write_step = [&](predict::PredictStep step, const predict::Prediction& p) {
        switch (step) {
            case predict::PredictStep::Inverted:
                write_inversion(capture, capture_path, options.invert.heldout,
                                model.heldout, p, out, report);
                break;
            case predict::PredictStep::Woven: {
                const fs::path patch_file = out / "patch.json";
                write_file_atomic(
                    patch_file, io::patch_to_json(p.weave.patch, p.weave.plies,
                                                  p.weave.relax, {{"pattern", a.pattern}})
                                        .dump()
                                    + "\n");
                report["weave"] = {{"patch", patch_file.string()},
                                   {"seconds", p.weave_seconds}};
                break;
            }
            case predict::PredictStep::Rendered:
                write_cloth(p.cloth.image, out / "cloth.exr");
                if (p.cloth.tiles_done < p.cloth.tiles) return;
                report["render"] = {{"image", (out / "cloth.exr").string()},
                                    {"spp", a.spp},
                                    {"seconds", p.cloth.seconds}};
                break;
            case predict::PredictStep::Compared:
                report["reference"] =
                    write_reference_cloth(*p.reference, p.cloth.image, out);
                report["reference"]["yarns"] = reference_yarns.string();
                report["reference"]["seconds"] = p.reference->seconds;
                break;
        }
        save_report();
    };
    const predict::Prediction p = predict::predict(capture, options, write_step);
    if (!p.complete) throw Interrupted{};
    // The result's one line, shown even with --quiet.
    fmt::print(stderr, "loom predict: {}; {} in {:.1f} s -> {}\n",
               summary_line(p.inversion, p.invert_seconds), a.pattern, total.seconds(),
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
    cmd->add_option("--density", a->density,
                    "The cloth's threads per cm, N or ENDS,PICKS (cotton and rayon plain "
                    "weaves 15-40, silk 60-150)")
        ->capture_default_str();
    cmd->add_option("--thickness", a->thickness,
                    "Threads this many times as thick as their spacing (near 1: a closed "
                    "cloth)")
        ->check(finite_number())
        ->capture_default_str();
    cmd->add_option("--spp", a->spp, "Samples per pixel of the fabric render")
        ->capture_default_str();
    cmd->add_option("--res", a->res, "Fabric render size in pixels")
        ->capture_default_str();
    cmd->add_option(
        "--reference-yarns", a->reference_yarns,
        "Also render the cloth with these yarns (a Mitsuba XML defining bsdfs "
        "'warp' and 'weft') and compare; default: truth_yarns.xml beside the "
        "capture");
    cmd->add_option(
        "--synthesize", a->synthesize,
        "Instead: write a synthetic capture (6 training, 2 held-out photos) here");
    cmd->add_option("--photo-size", a->photo_size, "With --synthesize: the photos' size")
        ->capture_default_str();
    cmd->add_flag(
        "--chiang", a->chiang,
        "With --synthesize: plies of Chiang fibers instead of the thread BCSDF");
    add_model_options(*cmd, a->model);
    cmd->callback([a] { run(*a); });
}

}  // namespace loom::app
