// loom invert: a fiber model (the thread BCSDF or a Chiang fiber) from photographs of a
// thread (loom.capture/1).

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
#include <loom/inverse/replay.h>
#include <loom/io/schemas/capture_json.h>
#include <loom/io/schemas/fiber_json.h>

#include "arguments.h"
#include "commands.h"
#include "inversion_outputs.h"
#include "plotting.h"

namespace loom::app {

namespace {

struct InvertArgs {
    std::string capture, out = "thread.json", sheets, loss_plot;
    int iterations = 0;    ///< 0: the default stages
    int refinements = -1;  ///< -1: the default stages'
    int scatterings = inverse::InvertOptions{}.vertices;
    std::string scale = "constant";
    std::uint64_t seed = 0;
    ModelArgs model;
};

void run(const InvertArgs& a) {
    require(a.iterations >= 0 && a.iterations <= 100000,
            "--iterations must be in [0, 100000]", "command line");
    require(a.refinements >= -1 && a.refinements <= 1000,
            "--refinements must be in [0, 1000]", "command line");
    const inverse::Capture capture = io::read_capture_file(a.capture);
    inverse::InvertOptions options;
    inverse::Capture heldout;
    apply_model_options(a.model, options, heldout);
    // The result's directory before the minutes of inversion, not after them.
    const std::filesystem::path out_dir = std::filesystem::path(a.out).parent_path();
    if (!out_dir.empty()) make_output_directory(out_dir);
    check_output_file(a.out);
    if (!a.sheets.empty()) make_output_directory(a.sheets);
    if (!a.loss_plot.empty()) check_plot_file(a.loss_plot);
    options.seed = a.seed;
    options.vertices = a.scatterings;
    options.scale = a.scale == "eq5" ? fiber::ScaleForm::Eq5 : fiber::ScaleForm::Constant;
    for (auto* stages : {&options.stages, &options.chiang_stages}) {
        if (a.iterations > 0)
            for (inverse::InvertStage& s : *stages) s.iterations = a.iterations;
        if (a.refinements >= 0) stages->back().refinements = a.refinements;
    }
    InterruptGuard interrupt;
    options.stop = &interrupt.flag();
    options.progress = [](const inverse::InvertStep& step) {
        if (step.refinement || step.iteration % 25 == 0)
            spdlog::info("{} stage {} {} {}: loss {:.5g}; {}", step.model, step.stage + 1,
                         step.validation   ? "validation refit"
                         : step.refinement ? "refinement"
                                           : "iteration",
                         step.iteration, step.loss, describe(step.params));
    };
    spdlog::info("{}: {} photos{}; inverting the {} model", a.capture,
                 capture.photos.size(),
                 options.heldout ? fmt::format(", {} held out", heldout.photos.size())
                                 : std::string(),
                 a.model.model);
    Timer timer;
    const inverse::InvertResult r = inverse::invert(capture, options);
    const inverse::ModelFit& best = r.best();
    nlohmann::ordered_json source = {
        {"capture", a.capture},          {"loss", best.loss},
        {"iterations", best.iterations}, {"complete", r.complete},
        {"seconds", timer.seconds()},    {"inversion", inversion_report(r)}};
    write_file_atomic(a.out, io::fiber_to_json(best.params, source).dump(2) + "\n");
    log_inversion(r);
    if (!a.sheets.empty()) {
        const std::vector<double> errors =
            write_inversion_sheets(capture, best.params, a.sheets);
        for (std::size_t k = 0; k < errors.size(); ++k)
            spdlog::info("photo {}: relative RMS error {:.2f} % ({}/{}_sheet.png)",
                         capture.photos[k].name, 100 * errors[k], a.sheets,
                         capture.photos[k].name);
    }
    if (!a.loss_plot.empty() && !best.losses.empty())
        write_loss_plot(best.losses, a.loss_plot);
    // The result's one line, shown even with --quiet.
    fmt::print(stderr, "loom invert: {} -> {}\n", summary_line(r, timer.seconds()),
               a.out);
    if (!r.complete) {
        spdlog::warn("interrupted: wrote the best parameters so far to {}", a.out);
        throw Interrupted{};
    }
}

}  // namespace

void add_invert_command(CLI::App& app) {
    auto a = std::make_shared<InvertArgs>();
    CLI::App* cmd = app.add_subcommand(
        "invert", "A fiber model from photographs of a thread (loom.capture/1)");
    cmd->add_option("capture", a->capture, "The capture description (JSON)")->required();
    cmd->add_option("--out", a->out, "Write the loom.thread/1 result here")
        ->capture_default_str();
    cmd->add_option(
        "--iterations", a->iterations,
        "Adam iterations per coarse-to-fine stage (default: the thread 150, 100, "
        "5; the Chiang fiber 100, 40)");
    cmd->add_option("--refinements", a->refinements,
                    "Levenberg-Marquardt evaluations after Adam in the last stage "
                    "(default: the thread 12, the Chiang fiber 8)");
    cmd->add_option("--seed", a->seed, "Seed of the replayed sampling")
        ->check(seed_value())
        ->capture_default_str();
    cmd->add_option("--scatterings", a->scatterings,
                    "Scattering events on the thread per replayed path (1: direct light)")
        ->check(CLI::Range(1, inverse::k_max_replay_vertices))
        ->capture_default_str();
    cmd->add_option("--scale", a->scale,
                    "Scale factors: constant lambdas or the supplement's eq. 5 in theta")
        ->check(CLI::IsMember({"constant", "eq5"}))
        ->capture_default_str();
    cmd->add_option("--sheets", a->sheets,
                    "Write photo | render | difference sheets (PNG) into this directory");
    cmd->add_option("--loss-plot", a->loss_plot, "Write the loss curve (PNG) here");
    add_model_options(*cmd, a->model);
    cmd->callback([a] { run(*a); });
}

}  // namespace loom::app
