// loom sim2d and loom sim3d: light through the cross-section of a thread (supplement
// sec. 1.2), and through a thread of rough fibers in 3D (sec. 2); with --shard, one part
// of such a run, and loom merge, the parts added up into the run's result.

#include <memory>
#include <optional>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <loom/core/atomic_file.h>
#include <loom/core/error.h>
#include <loom/core/interrupt.h>
#include <loom/core/timer.h>
#include <loom/io/formats/circles_file.h>
#include <loom/io/schemas/sim2d_json.h>

#include "arguments.h"
#include "commands.h"
#include "json_output.h"
#include "plotting.h"

namespace loom::app {

namespace {

struct Sim2dArgs {
    std::string fibers = "single";
    double thread_radius = 10;
    CLI::Option* thread_radius_option = nullptr;  ///< given? (a file's default differs)
    CLI::Option* configs_option = nullptr;
    std::string fiber_radius = "1";
    std::string sigma_a = "0", theta_i = "0";
    std::string out, plot, shard;
    bool rough = false;  ///< loom sim3d
    sim2d::Sim2dParams params;
};

sim2d::Sim2dParams make_params(Sim2dArgs& a) {
    sim2d::Sim2dParams p = a.params;
    p.thread_radius = a.thread_radius;
    p.sigma_a = parse_list(a.sigma_a, "--sigma-a");
    p.theta_i_deg = parse_list(a.theta_i, "--theta-i");
    // Checked even where it does not apply (single, given), like every number flag.
    const std::vector<double> fiber_radii = parse_list(a.fiber_radius, "--fiber-radius");
    if (a.fibers == "single") {
        p.fibers = sim2d::FiberSource::Single;
    } else if (a.fibers == "random") {
        p.fibers = sim2d::FiberSource::Random;
        p.fiber_radii = fiber_radii;
    } else {
        p.fibers = sim2d::FiberSource::Given;
        p.given = io::read_circles_file(a.fibers, a.thread_radius_option->count() > 0
                                                      ? std::optional(a.thread_radius)
                                                      : std::nullopt);
    }
    return p;
}

/// The figure for a run: a single circle's lobes (first theta_i and sigma_a), else every
/// curve.
void plot(const std::string& json_path, const std::string& png,
          const sim2d::Sim2dParams& params) {
    if (params.theta_bins > 0) {
        run_plot_script(
            "sim3d.py",
            fmt::format("fig10 {} {}", shell_quote(png), shell_quote(json_path)), png);
        return;
    }
    const bool single = params.fibers == sim2d::FiberSource::Single;
    std::string kind = single ? fmt::format("fig3 --theta-i {} --sigma-a {}",
                                            params.theta_i_deg[0], params.sigma_a[0])
                              : "curves";
    run_plot_script(
        "sim2d.py",
        fmt::format("{} {} {}", kind, shell_quote(png), shell_quote(json_path)), png);
}

void run(Sim2dArgs& a) {
    if (!a.out.empty()) check_output_file(a.out);
    if (!a.plot.empty()) check_plot_file(a.plot);
    sim2d::Sim2dParams params = make_params(a);
    if (a.rough)
        require(params.theta_bins >= 1,
                fmt::format("{} theta bins: need at least 1", params.theta_bins),
                "--theta-bins");
    if (params.fibers != sim2d::FiberSource::Random && a.configs_option->count() > 0)
        spdlog::warn(
            "--configs applies to random packings only; the cross-section is fixed");

    InterruptGuard interrupt;
    Timer timer;
    if (!a.shard.empty()) {
        const sim2d::Shard shard = sim2d::Shard::parse(a.shard);
        require(a.plot.empty(),
                "a shard has no distributions to plot: plot the merged run", "--plot");
        const sim2d::Sim2dTallies part =
            sim2d::trace_tallies(params, shard, &interrupt.flag());
        JsonOutput json(io::sim2d_part_to_json(params, a.fibers, part).dump() + "\n",
                        a.out, false, a.rough ? "sim3d" : "sim2d");
        spdlog::info("shard {}/{} in {:.1f} s", shard.index, shard.count,
                     timer.seconds());
        if (!part.complete) {
            spdlog::warn("interrupted: the part is marked incomplete (merge refuses it)");
            throw Interrupted{};
        }
        return;
    }
    sim2d::Sim2dRun run = sim2d::simulate(params, &interrupt.flag());
    std::string text = io::sim2d_to_json(params, a.fibers, run).dump() + "\n";

    for (const sim2d::Sim2dResult& r : run.results)
        spdlog::info(
            "r = {}, theta_i = {} deg, sigma_a = {}: scattered {:.4f}, "
            "unscattered {:.4f}, absorbed {:.4f}, lost {:.2e} ({} rays)",
            r.fiber_radius ? fmt::format("{}", *r.fiber_radius) : a.fibers, r.theta_i_deg,
            r.sigma_a, r.scattered, r.unscattered, r.absorbed, r.lost, r.rays);
    spdlog::info("{} results in {:.1f} s", run.results.size(), timer.seconds());

    JsonOutput json(text, a.out, !a.plot.empty(), a.rough ? "sim3d" : "sim2d");
    if (!run.complete)
        spdlog::warn("interrupted: wrote the {} results that finished{}",
                     run.results.size(), a.out.empty() ? "" : " to " + a.out);
    if (!a.plot.empty() && !run.results.empty()) plot(json.path(), a.plot, params);
    if (!run.complete) throw Interrupted{};
}

/// sim2d's options, and for sim3d (\p rough) the roughness and the theta bins.
void add_trace_command(CLI::App& app, bool rough) {
    auto a = std::make_shared<Sim2dArgs>();
    a->rough = rough;
    sim2d::Sim2dParams& p = a->params;
    if (rough) {
        p.theta_bins = 90;
        p.roughness = 0.1;
    }
    CLI::App* cmd =
        rough
            ? app.add_subcommand("sim3d",
                                 "Monte Carlo light transport in 3D through a thread of "
                                 "rough fibers, tallied in theta and phi")
            : app.add_subcommand(
                "sim2d",
                "Monte Carlo light transport through the cross-section of a thread");
    cmd->add_option("--fibers", a->fibers,
                    "single (one circle of radius R), random (packings), or a file of "
                    "circles 'x y r' per line")
        ->capture_default_str();
    a->thread_radius_option =
        cmd->add_option(
               "--thread-radius", a->thread_radius,
               "R, the thread's radius (for a file: default encloses all fibers)")
            ->check(finite_number())
            ->capture_default_str();
    cmd->add_option("--fiber-radius", a->fiber_radius, "r, one or a comma list (random)")
        ->capture_default_str();
    cmd->add_option("--gap", p.gap, "d, minimum gap between fibers (random)")
        ->check(finite_number())
        ->capture_default_str();
    cmd->add_option("--attempts", p.attempts, "M, placement attempts (random)")
        ->check(integer_in(1, k_int_max))
        ->capture_default_str();
    a->configs_option =
        cmd->add_option("--configs", p.configs, "Random packings per fiber radius")
            ->check(integer_in(1, k_int_max))
            ->capture_default_str();
    cmd->add_option("--rays", p.rays, "Rays per configuration")
        ->check(integer_in(1, std::numeric_limits<long long>::max()))
        ->capture_default_str();
    cmd->add_option("--eta", p.eta, "Fiber index of refraction")
        ->check(finite_number())
        ->capture_default_str();
    cmd->add_option("--sigma-a", a->sigma_a,
                    "Absorption coefficients per unit length, comma list (one trace)")
        ->capture_default_str();
    cmd->add_option("--theta-i", a->theta_i,
                    "Longitudinal incidence angles, degrees, list")
        ->capture_default_str();
    cmd->add_option("--bins", p.bins, "Azimuthal bins over [-180, 180) degrees")
        ->check(integer_in(2, k_int_max))
        ->capture_default_str();
    cmd->add_option("--seed", p.seed, "Random seed")
        ->check(seed_value())
        ->capture_default_str();
    cmd->add_option("--max-interactions", p.max_interactions,
                    "Interface events after which a ray counts as lost")
        ->check(integer_in(1, k_int_max))
        ->capture_default_str();
    cmd->add_flag("--include-unscattered", p.include_unscattered,
                  "Put rays that miss every fiber into the forward bin");
    if (rough) {
        cmd->add_option("--roughness", p.roughness,
                        "GGX alpha of the fiber surfaces, [0, 1]")
            ->check(finite_number())
            ->capture_default_str();
        cmd->add_option(
               "--theta-bins", p.theta_bins,
               "Longitudinal bins of the outgoing direction over [-90, 90] degrees")
            ->check(integer_in(1, k_int_max))
            ->capture_default_str();
    }
    cmd->add_option("--out", a->out,
                    rough ? "Write the loom.sim3d/1 JSON here (default: stdout)"
                          : "Write the loom.sim2d/1 JSON here (default: stdout)");
    cmd->add_option("--plot", a->plot, "Also draw the distributions into this PNG");
    cmd->add_option("--shard", a->shard,
                    rough ? "Trace part K of N (K/N) and write its loom.sim3d-part/1 for "
                            "loom merge"
                          : "Trace part K of N (K/N) and write its loom.sim2d-part/1 for "
                            "loom merge");
    cmd->callback([a] { run(*a); });
}

struct MergeArgs {
    std::vector<std::string> parts;
    std::string out, plot;
};

/// The first parameter in which \p a and \p b differ.
std::string first_difference(const nlohmann::json& a, const nlohmann::json& b) {
    for (const auto& [key, value] : a.items())
        if (!b.contains(key) || b[key] != value) return key;
    for (const auto& [key, value] : b.items())
        if (!a.contains(key)) return key;
    return "?";
}

void merge(const MergeArgs& a) {
    if (!a.out.empty()) check_output_file(a.out);
    if (!a.plot.empty()) check_plot_file(a.plot);
    // One part in memory at a time: each is checked against the first and added.
    std::optional<io::Sim2dPart> first;
    std::optional<sim2d::TallyMerger> merger;
    for (const std::string& path : a.parts) {
        io::Sim2dPart part = io::read_sim2d_part(path);
        if (!first) {
            merger.emplace(part.params);
            merger->add(part.tallies);
            part.tallies = {};
            first = std::move(part);
            continue;
        }
        const auto kind = [](const io::Sim2dPart& x) {
            return x.params.theta_bins > 0 ? "sim3d" : "sim2d";
        };
        require(kind(part) == kind(*first),
                fmt::format("a {} part among the {} parts of {}", kind(part),
                            kind(*first), a.parts[0]),
                path);
        // The params hold everything a run depends on, its "fibers" label too.
        require(part.params_json == first->params_json,
                fmt::format("a part of another run than {}: '{}' differs", a.parts[0],
                            first_difference(first->params_json, part.params_json)),
                path);
        merger->add(part.tallies);
    }
    const sim2d::Sim2dParams& params = first->params;
    const sim2d::Sim2dRun run = sim2d::normalise(params, merger->finish());
    JsonOutput json(io::sim2d_to_json(params, first->fibers_label, run).dump() + "\n",
                    a.out, !a.plot.empty(), "merge");
    spdlog::info("merged {} parts: {} results", a.parts.size(), run.results.size());
    if (!a.plot.empty()) plot(json.path(), a.plot, params);
}

}  // namespace

void add_sim2d_command(CLI::App& app) {
    add_trace_command(app, false);
}
void add_sim3d_command(CLI::App& app) {
    add_trace_command(app, true);
}
void add_merge_command(CLI::App& app) {
    auto a = std::make_shared<MergeArgs>();
    CLI::App* cmd = app.add_subcommand(
        "merge",
        "Add up the parts of a sim2d or sim3d run traced with --shard K/N into the "
        "run's result (the same bytes as the unsharded run)");
    cmd->add_option("parts", a->parts, "The N parts (loom.sim2d-part/1 or sim3d-part/1)")
        ->required();
    cmd->add_option("--out", a->out,
                    "Write the loom.sim2d/1 (sim3d/1) JSON here (default: stdout)");
    cmd->add_option("--plot", a->plot, "Also draw the distributions into this PNG");
    cmd->callback([a] { merge(*a); });
}

}  // namespace loom::app
