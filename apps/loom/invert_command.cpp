// loom invert: thread BCSDF parameters from photographs of a thread (loom.capture/1).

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
#include <loom/io/schemas/fit_json.h>

#include "arguments.h"
#include "commands.h"
#include "inversion_outputs.h"
#include "plotting.h"

namespace loom::app {

namespace {

struct InvertArgs {
    std::string capture, out = "thread.json", sheets, loss_plot;
    int iterations = 0;  ///< 0: the default stages
    int refinements = inverse::InvertOptions{}.stages.back().refinements;
    int scatterings = inverse::InvertOptions{}.vertices;
    std::string scale = "constant";
    std::uint64_t seed = 0;
};

std::string describe(const fiber::ThreadParams<double, 3>& t) {
    const fiber::ScaleFactors<double>& f = t.scale;
    const std::string scale =
        f.form == fiber::ScaleForm::Constant
            ? fmt::format("lambda ({:.3f}, {:.3f}, {:.3f})", f.lambda[0], f.lambda[1],
                          f.lambda[2])
            : fmt::format(
                "r0 ({:.3f}, {:.3f}, {:.3f}) r1a {:.3f} r2 ({:.3f}, {:.3f}, "
                "{:.3f})",
                f.r0a, f.r0b, f.r0c, f.r1a, f.r2a, f.r2b, f.r2c);
    return fmt::format(
        "sigma_a ({:.3f}, {:.3f}, {:.3f}) alpha ({:.3f}, {:.3f}, {:.3f}) "
        "beta ({:.3f}, {:.3f}, {:.3f}) {}",
        t.sigma_a[0], t.sigma_a[1], t.sigma_a[2], t.beta_m[0], t.beta_m[1], t.beta_m[2],
        t.beta_n[0], t.beta_n[1], t.beta_n[2], scale);
}

void run(const InvertArgs& a) {
    require(a.iterations >= 0 && a.iterations <= 100000,
            "--iterations must be in [0, 100000]", "command line");
    require(a.refinements >= 0 && a.refinements <= 1000,
            "--refinements must be in [0, 1000]", "command line");
    const inverse::Capture capture = io::read_capture_file(a.capture);
    // The result's directory before the minutes of inversion, not after them.
    const std::filesystem::path out_dir = std::filesystem::path(a.out).parent_path();
    if (!out_dir.empty()) make_output_directory(out_dir);
    check_output_file(a.out);
    if (!a.sheets.empty()) make_output_directory(a.sheets);
    if (!a.loss_plot.empty()) check_plot_file(a.loss_plot);
    inverse::InvertOptions options;
    options.seed = a.seed;
    options.vertices = a.scatterings;
    options.scale = a.scale == "eq5" ? fiber::ScaleForm::Eq5 : fiber::ScaleForm::Constant;
    if (a.iterations > 0)
        for (inverse::InvertStage& s : options.stages) s.iterations = a.iterations;
    options.stages.back().refinements = a.refinements;
    InterruptGuard interrupt;
    options.stop = &interrupt.flag();
    options.progress = [](const inverse::InvertStep& step) {
        if (step.refinement || step.iteration % 25 == 0)
            spdlog::info("stage {} {} {}: loss {:.5g}; {}", step.stage + 1,
                         step.refinement ? "refinement" : "iteration", step.iteration,
                         step.loss, describe(step.params));
    };
    spdlog::info("{}: {} photos; inverting {} parameters", a.capture,
                 capture.photos.size(), inverse::parameter_names(options.scale).size());
    Timer timer;
    const inverse::InvertResult r = inverse::invert(capture, options);
    nlohmann::ordered_json source = {{"capture", a.capture},
                                     {"loss", r.loss},
                                     {"iterations", r.iterations},
                                     {"complete", r.complete},
                                     {"seconds", timer.seconds()}};
    write_file_atomic(a.out, io::thread_to_json(r.params, source).dump(2) + "\n");
    spdlog::info("loss {:.5g} after {} iterations ({:.1f} s): {}", r.loss, r.iterations,
                 timer.seconds(), describe(r.params));
    if (!a.sheets.empty()) {
        const std::vector<double> errors =
            write_inversion_sheets(capture, r.params, a.sheets);
        for (std::size_t k = 0; k < errors.size(); ++k)
            spdlog::info("photo {}: relative RMS error {:.2f} % ({}/{}_sheet.png)",
                         capture.photos[k].name, 100 * errors[k], a.sheets,
                         capture.photos[k].name);
    }
    if (!a.loss_plot.empty() && !r.losses.empty()) write_loss_plot(r.losses, a.loss_plot);
    if (!r.complete) {
        spdlog::warn("interrupted: wrote the best parameters so far to {}", a.out);
        throw Interrupted{};
    }
}

}  // namespace

void add_invert_command(CLI::App& app) {
    auto a = std::make_shared<InvertArgs>();
    CLI::App* cmd = app.add_subcommand(
        "invert",
        "Thread BCSDF parameters from photographs of a thread (loom.capture/1)");
    cmd->add_option("capture", a->capture, "The capture description (JSON)")->required();
    cmd->add_option("--out", a->out, "Write the loom.thread/1 result here")
        ->capture_default_str();
    cmd->add_option("--iterations", a->iterations,
                    "Adam iterations per coarse-to-fine stage (default: 150, 100, 30)");
    cmd->add_option("--refinements", a->refinements,
                    "Levenberg-Marquardt evaluations after Adam in the last stage")
        ->capture_default_str();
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
    cmd->callback([a] { run(*a); });
}

}  // namespace loom::app
