// loom predict: photographs of a thread -> its thread BCSDF (inversion) -> the predicted
// look of a fabric woven from it, wrapped around a cylinder.

#include <filesystem>
#include <memory>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <loom/core/atomic_file.h>
#include <loom/core/error.h>
#include <loom/core/interrupt.h>
#include <loom/core/timer.h>
#include <loom/inverse/invert.h>
#include <loom/inverse/synthetic.h>
#include <loom/io/scene/scene_build.h>
#include <loom/io/scene/scene_xml.h>
#include <loom/io/schemas/capture_json.h>
#include <loom/io/schemas/fit_json.h>
#include <loom/io/schemas/patch_json.h>
#include <loom/yarn/relax.h>

#include "cloth_outputs.h"
#include "commands.h"
#include "inversion_outputs.h"

namespace loom::app {

namespace {

namespace fs = std::filesystem;

struct PredictArgs {
    std::string capture, out = "out/predict", pattern = "plain", synthesize,
                         reference_yarns;
    int spp = 64, res = 256, photo_size = 128;
    bool chiang = false;
};

fs::path scenes_dir() {
    return fs::path(LOOM_SOURCE_DIR) / "scenes";
}

/// \brief The yarns of scenes/fabric_cylinder.xml for `-D yarns=` (a `warp` and a `weft`
/// bsdf): the plies of a synthetic capture as they really scatter, so that `loom
/// predict` can weave the true thread too. \p fiber: Chiang's model; none: the thread
/// BCSDF of truth.json beside the file.
std::string truth_yarns_xml(const std::optional<fiber::ChiangParams<Float, 3>>& fiber) {
    std::string bsdfs;
    for (const char* id : {"warp", "weft"})
        bsdfs += fiber ? fmt::format(R"(    <bsdf type="hair" id="{}">
        <rgb name="sigma_a" value="{}, {}, {}"/>
        <float name="longitudinal_roughness" value="{}"/>
        <float name="azimuthal_roughness" value="{}"/>
        <float name="scale_tilt" value="{}"/>
        <float name="int_ior" value="{}"/>
    </bsdf>
)",
                                     id, fiber->sigma_a[0], fiber->sigma_a[1],
                                     fiber->sigma_a[2], fiber->beta_m, fiber->beta_n,
                                     fiber->alpha, fiber->eta)
                       : fmt::format(R"(    <bsdf type="thread" id="{}">
        <string name="filename" value="truth.json"/>
    </bsdf>
)",
                                     id);
    return fmt::format(
        R"(<!-- The yarns this capture's photos show: loom predict weaves them too, beside
     the predicted cloth (scenes/fabric_cylinder.xml -D yarns=truth_yarns.xml). -->
<scene version="3.0.0">
{}</scene>
)",
        bsdfs);
}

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
    write_file_atomic(
        dir / "truth_yarns.xml",
        truth_yarns_xml(chiang ? std::optional(fiber_params) : std::nullopt));
}

/// scenes/fabric_cylinder.xml: a patch on a cylinder of radius 30 and height 80.
constexpr double k_cylinder_radius = 30, k_cylinder_height = 80;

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
    // The yarns the photos really show, to weave beside the predicted ones: the option's,
    // or truth_yarns.xml beside a synthetic capture. Checked here, not after inverting.
    fs::path reference_yarns = a.reference_yarns;
    if (reference_yarns.empty()
        && fs::exists(capture_path.parent_path() / "truth_yarns.xml"))
        reference_yarns = capture_path.parent_path() / "truth_yarns.xml";
    if (!reference_yarns.empty()) {
        require(fs::is_regular_file(reference_yarns),
                fmt::format("--reference-yarns: no file '{}'", reference_yarns.string()),
                "command line");
        reference_yarns = fs::absolute(reference_yarns);
        io::load_scene(scenes_dir() / "fabric_cylinder.xml",
                       {{"yarns", reference_yarns.string()}, {"res", "16"}});
    }
    const fs::path out(a.out);
    make_output_directory(out);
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
    report["thread"] = io::thread_to_json(r.params, {});
    // The report so far after every step, so that an interrupted run keeps it.
    const auto save_report = [&] {
        report["seconds"] = total.seconds();
        write_file_atomic(out / "report.json", report.dump(2) + "\n");
    };
    save_report();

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
    save_report();

    // 3. Render it on a cylinder, and beside it the cloth woven from the reference yarns.
    timer.restart();
    const std::string sigma = fmt::format("{}, {}, {}", r.params.sigma_a[0],
                                          r.params.sigma_a[1], r.params.sigma_a[2]);
    io::SceneDefines defines = {
        {"patch", fs::absolute(patch_file).string()},
        {"thread", fs::absolute(thread_file).string()},
        {"patch_u",
         fmt::format("{}", patch.lattice_a.x() / (2 * Pi * k_cylinder_radius))},
        {"patch_v", fmt::format("{}", patch.lattice_b.y() / k_cylinder_height)},
        {"warp_sigma", sigma},
        {"weft_sigma", sigma},
        {"spp", std::to_string(a.spp)},
        {"res", std::to_string(a.res)}};
    const fs::path cylinder = scenes_dir() / "fabric_cylinder.xml";
    const render::Scene scene = io::load_scene(cylinder, defines);
    const render::Image cloth = write_cloth(scene, out / "cloth.exr", interrupt.flag());
    report["render"] = {{"image", (out / "cloth.exr").string()},
                        {"spp", a.spp},
                        {"seconds", timer.seconds()}};
    save_report();
    if (!reference_yarns.empty()) {
        timer.restart();
        defines["yarns"] = reference_yarns.string();
        report["reference"] = compare_with_reference(
            scene, cloth, io::load_scene(cylinder, defines), out, interrupt.flag());
        report["reference"]["yarns"] = reference_yarns.string();
        report["reference"]["seconds"] = timer.seconds();
        save_report();
    }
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
    cmd->callback([a] { run(*a); });
}

}  // namespace loom::app
