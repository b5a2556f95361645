// loom furnace: the white-furnace report of a fiber model.

#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <loom/core/atomic_file.h>
#include <loom/core/error.h>
#include <loom/core/rng.h>
#include <loom/core/timer.h>
#include <loom/fiber/furnace.h>
#include <loom/io/fiber_models.h>
#include <loom/io/schemas/json_read.h>

#include "arguments.h"
#include "commands.h"

namespace loom::app {

namespace {

using ChiangIo = io::FiberModelIo<fiber::ChiangBcsdf<Float, 3>>;
using ThreadIo = io::FiberModelIo<fiber::ThreadBcsdf<Float, 3>>;

struct FurnaceArgs {
    std::string model = "chiang";
    double beta_m = 0.3, beta_n = 0.3, alpha = 2, eta = 1.55, theta_o = 0;
    std::string sigma_a = "0", color, melanin;
    std::uint64_t samples = 1 << 20, seed = 0;
    std::string estimator = "sampled";
    bool sweep = false;
    std::string out, thread;  ///< thread: a loom.thread/1 file instead of a Chiang fiber
};

fiber::ChiangParams<Float, 3> chiang_params(const FurnaceArgs& a, double beta_m,
                                            double beta_n) {
    fiber::ChiangParams<Float, 3> p;
    p.beta_m = Float(beta_m);
    p.beta_n = Float(beta_n);
    p.alpha = Float(a.alpha);
    p.eta = Float(a.eta);
    if (!a.color.empty()) {
        p.sigma_a = fiber::sigma_a_from_color(parse_rgb(a.color, "--color"), p.beta_n);
    } else if (!a.melanin.empty()) {
        std::vector<double> m = parse_list(a.melanin, "--melanin");
        require(m.size() == 1 || m.size() == 2,
                "expected EUMELANIN or EUMELANIN,PHEOMELANIN", "--melanin");
        p.sigma_a =
            fiber::sigma_a_from_melanin(Float(m[0]), Float(m.size() > 1 ? m[1] : 0));
    } else {
        p.sigma_a = parse_rgb(a.sigma_a, "--sigma-a");
    }
    return p;
}

nlohmann::ordered_json to_json(const RGB& c) {
    return {io::shortest(c[0]), io::shortest(c[1]), io::shortest(c[2])};
}

fiber::FurnaceOptions furnace_options(const FurnaceArgs& a) {
    fiber::FurnaceOptions o;
    o.theta_o_deg = a.theta_o;
    o.samples = a.samples;
    o.seed = a.seed;
    o.estimator = a.estimator == "uniform" ? fiber::FurnaceEstimator::Uniform
                                           : fiber::FurnaceEstimator::Sampled;
    return o;
}

void emit(const nlohmann::ordered_json& j, const std::string& out) {
    // One line on standard output (easy to pipe), indented in files.
    if (out.empty())
        std::puts(j.dump().c_str());
    else
        write_file_atomic(out, j.dump(2) + "\n");
}

/// One model, one theta_o: the JSON object {"albedo": [r,g,b], "stderr": [r,g,b], ...}.
void run_single(const FurnaceArgs& a) {
    nlohmann::ordered_json params;
    const fiber::Bcsdf model = [&] {
        if (!a.thread.empty()) {
            params = {{"model", fiber::ThreadBcsdf<Float, 3>::name}, {"file", a.thread}};
            return fiber::make_bcsdf(ThreadIo::read_file(a.thread));
        }
        const fiber::ChiangParams<Float, 3> p = chiang_params(a, a.beta_m, a.beta_n);
        params = ChiangIo::to_json(p);
        return fiber::make_bcsdf(p);
    }();
    fiber::FurnaceResult r = fiber::directional_albedo(model, furnace_options(a));
    emit({{"schema", "loom.furnace/1"},
          {"albedo", to_json(r.albedo)},
          {"stderr", to_json(r.std_error)},
          {"params", params},
          {"theta_o_deg", a.theta_o},
          {"estimator", a.estimator},
          {"samples", a.samples},
          {"seed", a.seed}},
         a.out);
}

/// The energy test of a fitted thread (the supplement's Fig. 9 in numbers): its albedo
/// against theta_o with both estimators. With sigma_a = 0 it must not exceed 1; it
/// throws Error (after the report) when it does by more than 4 standard errors.
void run_thread_sweep(const FurnaceArgs& a) {
    const fiber::ThreadParams<Float, 3> params =
        fiber::cast_params<Float>(ThreadIo::read_file(a.thread));
    const fiber::Bcsdf model = fiber::make_bcsdf(params);
    const std::vector<double> thetas = {0, 15, 30, 45, 60, 75, 85, 89};
    Timer timer;
    std::printf(
        "Loom furnace report: thread %s, sigma_a (%g, %g, %g), %llu samples per "
        "angle, seed %llu.\nDirectional albedo (mean over channels) averaged over "
        "the thread width h.\n\n%10s %22s %22s\n",
        a.thread.c_str(), params.sigma_a[0], params.sigma_a[1], params.sigma_a[2],
        static_cast<unsigned long long>(a.samples),
        static_cast<unsigned long long>(a.seed), "theta_o", "sampled", "uniform");
    double worst = 0;
    for (std::size_t i = 0; i < thetas.size(); ++i) {
        fiber::FurnaceOptions o = furnace_options(a);
        o.theta_o_deg = thetas[i];
        o.seed = Rng::splitmix64(a.seed) + i;
        o.estimator = fiber::FurnaceEstimator::Sampled;
        fiber::FurnaceResult rs = fiber::directional_albedo(model, o);
        o.estimator = fiber::FurnaceEstimator::Uniform;
        fiber::FurnaceResult ru = fiber::directional_albedo(model, o);
        worst = std::max(worst, double(rs.albedo.average() - 4 * rs.std_error.average()));
        std::printf("%10g %14.4f+-%.4f %14.4f+-%.4f\n", thetas[i], rs.albedo.average(),
                    rs.std_error.average(), ru.albedo.average(), ru.std_error.average());
    }
    std::printf("\nLargest albedo - 4 standard errors: %.4f (%.1f s). Energy: %s.\n",
                worst, timer.seconds(), worst <= 1 ? "conserved" : "GAINED");
    std::fflush(stdout);
    require(worst <= 1,
            fmt::format("the thread gains energy: albedo {:.4f} more than 4 standard "
                        "errors above 1",
                        worst),
            a.thread);
}

/// One cell of the beta_m x beta_n sweep: both estimators' albedo.
struct SweepCell {
    double beta_m, beta_n;
    fiber::FurnaceResult sampled, uniform;
};

/// The sweep as loom.furnace-sweep/1 JSON in --out.
void write_sweep_json(const FurnaceArgs& a, const fiber::ChiangParams<Float, 3>& first,
                      const std::vector<SweepCell>& cells) {
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    for (const SweepCell& c : cells)
        rows.push_back({{"beta_m", c.beta_m},
                        {"beta_n", c.beta_n},
                        {"sampled", to_json(c.sampled.albedo)},
                        {"sampled_stderr", to_json(c.sampled.std_error)},
                        {"uniform", to_json(c.uniform.albedo)},
                        {"uniform_stderr", to_json(c.uniform.std_error)}});
    emit({{"schema", "loom.furnace-sweep/1"},
          {"params", ChiangIo::to_json(first)},
          {"theta_o_deg", a.theta_o},
          {"samples", a.samples},
          {"seed", a.seed},
          {"cells", rows}},
         a.out);
}

/// The beta_m x beta_n sweep of pbrt's furnace tests with both estimators, as two tables
/// on stdout (and JSON with --out). Cell k uses seed splitmix64(seed) + k, so cells are
/// independent of each other. With sigma_a = 0 the report ends in PASS or FAIL; after a
/// FAIL it throws Error, so the command exits non-zero.
void run_sweep(const FurnaceArgs& a) {
    const std::vector<double> betas = {0.1, 0.3, 0.5, 0.7, 0.9};
    std::vector<SweepCell> cells;
    Timer timer;
    auto first = chiang_params(a, betas[0], betas[0]);
    for (double bm : betas)
        for (double bn : betas) {
            fiber::Bcsdf model = fiber::make_bcsdf(chiang_params(a, bm, bn));
            fiber::FurnaceOptions o = furnace_options(a);
            o.seed = Rng::splitmix64(a.seed) + cells.size();
            o.estimator = fiber::FurnaceEstimator::Sampled;
            fiber::FurnaceResult rs = fiber::directional_albedo(model, o);
            o.estimator = fiber::FurnaceEstimator::Uniform;
            cells.push_back({bm, bn, rs, fiber::directional_albedo(model, o)});
        }

    std::printf(
        "Loom furnace report: Chiang fiber, eta %g, alpha %g deg, sigma_a (%g, %g, %g),\n"
        "theta_o %g deg, %llu samples per cell, seed %llu.\n"
        "Directional albedo (mean over channels) averaged over the fiber width h.\n",
        a.eta, a.alpha, first.sigma_a[0], first.sigma_a[1], first.sigma_a[2], a.theta_o,
        static_cast<unsigned long long>(a.samples),
        static_cast<unsigned long long>(a.seed));
    double worst_sampled = 0, worst_uniform = 0;
    for (bool uniform : {false, true}) {
        std::printf(uniform ? "\nwi uniform on the sphere (+- standard error):\n"
                            : "\nwi from the model's importance sampling:\n");
        std::printf("beta_m \\ beta_n");
        for (double bn : betas) std::printf("%18.1f", bn);
        std::printf("\n");
        for (std::size_t i = 0; i < cells.size(); ++i) {
            const fiber::FurnaceResult& r = uniform ? cells[i].uniform : cells[i].sampled;
            double mean = r.albedo.average();
            (uniform ? worst_uniform : worst_sampled) =
                std::max(uniform ? worst_uniform : worst_sampled, std::abs(mean - 1));
            if (i % betas.size() == 0) std::printf("%14.1f ", cells[i].beta_m);
            std::printf("  %8.4f+-%.4f", mean, r.std_error.average());
            if (i % betas.size() == betas.size() - 1) std::printf("\n");
        }
    }
    std::printf(
        "\nLargest |albedo - 1|: %.4f importance-sampled, %.4f uniform (%.1f s).\n",
        worst_sampled, worst_uniform, timer.seconds());
    const bool white = first.sigma_a.is_black(),
               pass = worst_sampled <= 0.01 && worst_uniform <= 0.05;
    if (white)
        std::printf(
            "White furnace (sigma_a = 0): %s (pbrt's bounds: 1 +- 0.01 sampled, "
            "1 +- 0.05 uniform).\n",
            pass ? "PASS" : "FAIL");
    std::fflush(stdout);

    if (!a.out.empty()) write_sweep_json(a, first, cells);
    require(!white || pass,
            fmt::format("the white furnace test failed: largest |albedo - 1| {:.4f} "
                        "sampled (bound 0.01), {:.4f} uniform (bound 0.05)",
                        worst_sampled, worst_uniform),
            "furnace --sweep");
}

}  // namespace

void add_furnace_command(CLI::App& app) {
    auto args = std::make_shared<FurnaceArgs>();
    CLI::App* cmd = app.add_subcommand(
        "furnace", "Directional albedo of a fiber model (white furnace test)");
    cmd->add_option("--model", args->model, "Fiber model")
        ->check(CLI::IsMember({"chiang"}))
        ->capture_default_str();
    cmd->add_option("--beta-m", args->beta_m, "Longitudinal roughness in [0.01, 1]")
        ->capture_default_str();
    cmd->add_option("--beta-n", args->beta_n, "Azimuthal roughness in [0.01, 1]")
        ->capture_default_str();
    cmd->add_option("--alpha", args->alpha, "Scale tilt in degrees, [-45, 45]")
        ->capture_default_str();
    cmd->add_option("--eta", args->eta, "Index of refraction, (1, 4]")
        ->capture_default_str();
    cmd->add_option("--sigma-a", args->sigma_a,
                    "Absorption per unit radius: one value or R,G,B")
        ->capture_default_str();
    cmd->add_option("--color", args->color,
                    "Set sigma_a from a multiple-scattering colour R,G,B in (0, 1]");
    cmd->add_option("--melanin", args->melanin,
                    "Set sigma_a from melanin: EUMELANIN[,PHEOMELANIN]");
    cmd->add_option("--theta-o", args->theta_o, "Longitudinal angle of wo, degrees")
        ->capture_default_str();
    cmd->add_option("--samples", args->samples, "Monte Carlo samples")
        ->check(integer_in(0, std::numeric_limits<std::int64_t>::max()))
        ->capture_default_str();
    cmd->add_option("--seed", args->seed, "Random seed")
        ->check(seed_value())
        ->capture_default_str();
    cmd->add_option("--estimator", args->estimator, "sampled (BCSDF sampling) or uniform")
        ->check(CLI::IsMember({"sampled", "uniform"}))
        ->capture_default_str();
    cmd->add_flag("--sweep", args->sweep,
                  "Report the beta_m x beta_n sweep with both estimators as a table; "
                  "exit code 2 after a FAIL (or a thread that gains energy)");
    cmd->add_option("--out", args->out, "Write the JSON here instead of standard output");
    cmd->add_option(
        "--thread", args->thread,
        "A fitted thread (loom.thread/1) instead of a Chiang fiber; with --sweep, "
        "its albedo against theta_o");
    cmd->callback([args] {
        if (!args->out.empty()) check_output_file(args->out);
        if (args->sweep && !args->thread.empty())
            run_thread_sweep(*args);
        else if (args->sweep)
            run_sweep(*args);
        else
            run_single(*args);
    });
}

}  // namespace loom::app
