// loom fit: the thread BCSDF and the Zhu baselines fitted to sim2d distributions
// (supplement sec. 1.3).

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <loom/core/atomic_file.h>
#include <loom/core/error.h>
#include <loom/core/interrupt.h>
#include <loom/core/timer.h>
#include <loom/io/schemas/fit_json.h>
#include <loom/io/schemas/sim2d_json.h>

#include "arguments.h"
#include "commands.h"
#include "json_output.h"
#include "plotting.h"

namespace loom::app {

namespace {

struct FitArgs {
    std::string target, model = "thread", out, plot, thread_out;
    std::string fiber_radius, sigma_a, theta_i;  ///< selections (empty: all)
    bool joint = false;
    fit::FitOptions options;
};

bool selected(const std::vector<double>& wanted, double value) {
    if (wanted.empty()) return true;
    return std::any_of(wanted.begin(), wanted.end(), [&](double w) {
        return std::abs(w - value) <= 1e-9 * std::max(1.0, std::abs(w));
    });
}

/// Groups the selected results by (fiber radius, sigma_a), angles in file order.
std::vector<fit::TargetGroup> make_groups(const io::Sim2dFile& file, const FitArgs& a) {
    const std::vector<double> radii = a.fiber_radius.empty()
                                          ? std::vector<double>{}
                                          : parse_list(a.fiber_radius, "--fiber-radius");
    const std::vector<double> sigmas =
        a.sigma_a.empty() ? std::vector<double>{} : parse_list(a.sigma_a, "--sigma-a");
    const std::vector<double> thetas =
        a.theta_i.empty() ? std::vector<double>{} : parse_list(a.theta_i, "--theta-i");

    std::vector<fit::TargetGroup> groups;
    std::map<std::pair<double, double>, size_t> index;
    for (const sim2d::Sim2dResult& r : file.results) {
        const double radius = r.fiber_radius.value_or(-1);
        if ((r.fiber_radius && !selected(radii, *r.fiber_radius))
            || (!r.fiber_radius && !radii.empty()) || !selected(sigmas, r.sigma_a)
            || !selected(thetas, r.theta_i_deg))
            continue;
        auto [it, added] = index.try_emplace({radius, r.sigma_a}, groups.size());
        if (added) {
            fit::TargetGroup g;
            g.fiber_radius = r.fiber_radius;
            g.sigma_a = r.sigma_a;
            // Starting sigma_a per unit thread radius: the fibers fill a fraction of the
            // thread, so a chord of the thread meets that fraction of absorber.
            const double fill = r.packing_fraction > 0 ? r.packing_fraction : 1.0;
            g.sigma_a_guess = r.sigma_a * file.thread_radius * fill;
            groups.push_back(std::move(g));
        }
        groups[it->second].angles.push_back(
            {r.theta_i_deg, r.intensity, file.theta_bins});
    }
    require(!groups.empty(), "no result of the target matches the selection",
            "--fiber-radius/--sigma-a/--theta-i");
    return groups;
}

std::string out_stem(const std::string& out) {
    std::filesystem::path p(out);
    return (p.parent_path() / p.stem()).string();
}

void run(FitArgs& a) {
    for (const std::string& file : {a.out, a.thread_out})
        if (!file.empty()) check_output_file(file);
    if (!a.plot.empty()) check_plot_file(a.plot);
    io::Sim2dFile file = io::read_sim2d_file(a.target);
    if (!file.complete)
        spdlog::warn("{} is from an interrupted simulation; fitting what it holds",
                     a.target);
    fit::FitOptions options = a.options;
    options.model = fit::parse_model(a.model);
    options.joint = a.joint;
    options.eta = file.eta;
    std::vector<fit::TargetGroup> groups = make_groups(file, a);

    size_t n_fits = 0;
    for (const fit::TargetGroup& g : groups) n_fits += a.joint ? 1 : g.angles.size();
    const bool writes_thread = options.model == fit::ModelKind::Thread
                               && (!a.thread_out.empty() || !a.out.empty());
    if (!a.thread_out.empty()) {
        require(options.model == fit::ModelKind::Thread,
                "only --model thread makes a thread BCSDF", "--thread-out");
        require(n_fits == 1,
                fmt::format("a loom.thread/1 file holds one thread and this run makes {} "
                            "fits; select one with --fiber-radius, --sigma-a, --theta-i",
                            n_fits),
                "--thread-out");
    }
    fit::check_groups(groups, options);
    spdlog::info("fitting the {} model to {} target{} of {} ({} fit{}, {})",
                 fit::model_name(options.model), n_fits, n_fits == 1 ? "" : "s", a.target,
                 n_fits, n_fits == 1 ? "" : "s",
                 a.joint ? "joint over theta_i" : "per angle");

    InterruptGuard interrupt;
    Timer timer;
    std::vector<fit::FitResult> results =
        fit::fit_groups(groups, options, &interrupt.flag());
    // fit_groups leaves fits out only when its stop flag is set: a fit missing without a
    // Ctrl-C is not an interruption, and must not be reported as one.
    const bool complete = results.size() == n_fits;
    require(complete || interrupt.interrupted(),
            fmt::format("{} of {} fits did not finish", n_fits - results.size(), n_fits),
            "fit");
    for (const fit::FitResult& r : results) {
        const fit::TargetGroup& g = groups[size_t(r.group)];
        for (const fit::AngleFit& f : r.angles)
            spdlog::info(
                "r = {}, sigma_a = {}, theta_i = {} deg: relative L2 {:.4f}, max "
                "abs {:.3g} ({} iterations{})",
                g.fiber_radius ? fmt::format("{}", *g.fiber_radius) : "-", g.sigma_a,
                f.theta_i_deg, f.relative_l2, f.max_abs, r.iterations,
                r.converged ? "" : ", not converged");
    }
    spdlog::info("{} fits in {:.1f} s", results.size(), timer.seconds());

    io::FitRunInfo info{a.target, timer.seconds(), complete};
    std::string text = io::fit_to_json(results, groups, options, info).dump() + "\n";
    JsonOutput json(text, a.out, !a.plot.empty(), "fit");
    if (writes_thread && results.size() == 1 && n_fits == 1) {
        const std::string path =
            a.thread_out.empty() ? out_stem(a.out) + ".thread.json" : a.thread_out;
        const fit::TargetGroup& g = groups[size_t(results[0].group)];
        nlohmann::ordered_json source = {
            {"fit",
             a.out.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(a.out)},
            {"target", a.target},
            {"fiber_radius", g.fiber_radius ? nlohmann::ordered_json(*g.fiber_radius)
                                            : nlohmann::ordered_json()},
            {"sim_sigma_a", g.sigma_a},
            {"mode", a.joint ? "joint" : "per-angle"},
            {"note",
             "alpha (longitudinal roughness) and the tilt are fitted by sim3d targets "
             "only"}};
        write_file_atomic(path,
                          io::thread_to_json(*results[0].thread, source).dump(2) + "\n");
        spdlog::info("wrote the fitted thread to {}", path);
    }
    if (!complete)
        spdlog::warn("interrupted: wrote the {} of {} fits that finished", results.size(),
                     n_fits);
    if (!a.plot.empty() && !results.empty()) {
        const bool sim3d = file.theta_bins > 0;  // 2D curves: sim3d.py draws them
        run_plot_script(sim3d ? "sim3d.py" : "fit.py",
                        fmt::format("{} {} {}", sim3d ? "fit" : "curves",
                                    shell_quote(a.plot), shell_quote(json.path())),
                        a.plot);
    }
    if (!complete) throw Interrupted{};
}

}  // namespace

void add_fit_command(CLI::App& app) {
    auto a = std::make_shared<FitArgs>();
    fit::FitOptions& o = a->options;
    CLI::App* cmd = app.add_subcommand(
        "fit",
        "Fit the thread BCSDF (or a Zhu baseline) to sim2d distributions with Adam");
    cmd->add_option("--target", a->target, "A loom.sim2d/1 file")->required();
    cmd->add_option("--model", a->model, "thread, zhu or zhu-improved")
        ->check(CLI::IsMember({"thread", "zhu", "zhu-improved"}))
        ->capture_default_str();
    cmd->add_flag("--joint", a->joint,
                  "One fit per (fiber radius, sigma_a) over all its theta_i (thread: "
                  "lambda_p from eq. 5); default: one fit per angle");
    cmd->add_option("--out", a->out, "Write the loom.fit/1 JSON here (default: stdout)");
    cmd->add_option("--plot", a->plot, "Also draw target and model curves into this PNG");
    cmd->add_option("--thread-out", a->thread_out,
                    "Where the fitted loom.thread/1 goes (default: OUT's stem + "
                    ".thread.json, when the run makes one thread fit)");
    cmd->add_option("--fiber-radius", a->fiber_radius,
                    "Fit only these fiber radii (list)");
    cmd->add_option("--sigma-a", a->sigma_a, "Fit only these simulated sigma_a (list)");
    cmd->add_option("--theta-i", a->theta_i, "Fit only these theta_i, degrees (list)");
    cmd->add_option("--restarts", o.restarts, "Adam restarts per fit (the best is kept)")
        ->check(integer_in(0, k_int_max))
        ->capture_default_str();
    cmd->add_option("--iterations", o.adam.max_iterations,
                    "Most Adam iterations per restart")
        ->check(integer_in(0, k_int_max))
        ->capture_default_str();
    cmd->add_option("--heights", o.heights,
                    "Offsets h across the width in the model curve")
        ->check(integer_in(0, k_int_max))
        ->capture_default_str();
    cmd->add_option("--seed", o.seed, "Seed of the restart perturbations")
        ->check(seed_value())
        ->capture_default_str();
    cmd->callback([a] { run(*a); });
}

}  // namespace loom::app
