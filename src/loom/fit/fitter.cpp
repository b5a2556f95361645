#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <loom/core/error.h>
#include <loom/core/parallel.h>
#include <loom/core/progress.h>
#include <loom/core/rng.h>
#include <loom/core/timer.h>
#include <loom/fit/fitter.h>
#include <loom/math/autodiff.h>

namespace loom::fit {

namespace {

using D = Dual<MaxParameters>;

/// One fit: a group's targets (all of them when joint, else one).
struct Job {
    int group;
    std::vector<const FitTarget*> targets;
};

struct Restart {
    AdamResult adam;
    double seconds = 0;
};

TargetSummary summarise(const FitTarget& t, size_t bins, double sigma_a_guess) {
    const double w = 2 * Pi / double(bins);
    const int rows = std::max(1, t.theta_bins);
    const double row_width = t.theta_bins > 0 ? Pi / t.theta_bins : 1.0;
    TargetSummary s;
    s.sigma_a_guess = sigma_a_guess;
    for (int r = 0; r < rows; ++r)
        for (size_t k = 0; k < bins; ++k) {
            double phi = -Pi + (double(k) + 0.5) * w;
            (std::abs(phi) < PiOver2 ? s.forward : s.back) +=
                t.intensity[size_t(r) * bins + k] * w * row_width;
        }
    return s;
}

/// The bins of a target row (phi) and the theta rows, as the first target has them: every
/// target must match them.
struct TargetGrid {
    size_t bins = 0;
    int theta_bins = 0;
};

TargetGrid target_grid(const std::vector<TargetGroup>& groups) {
    if (groups.empty() || groups.front().angles.empty()) return {};
    const FitTarget& first = groups.front().angles.front();
    return {first.intensity.size() / size_t(std::max(1, first.theta_bins)),
            first.theta_bins};
}

void check_target(const FitTarget& t, size_t bins, int theta_bins) {
    require(t.theta_bins == theta_bins,
            "targets mix sim2d and sim3d distributions (or theta bin counts)", "fit");
    const size_t expected = bins * size_t(std::max(1, theta_bins));
    require(t.intensity.size() == expected && bins >= 4,
            fmt::format("target at theta_i = {} has {} bins; expected {} (>= 4 in phi)",
                        t.theta_i_deg, t.intensity.size(), expected),
            "fit");
    double norm = 0;
    for (double v : t.intensity) {
        require(std::isfinite(v) && v >= 0,
                fmt::format("target at theta_i = {} has a negative or non-finite bin",
                            t.theta_i_deg),
                "fit");
        norm += v * v;
    }
    require(norm > 0, fmt::format("target at theta_i = {} is all zero", t.theta_i_deg),
            "fit");
    // The loss divides by the squared norm: it must be a finite double.
    require(std::isfinite(norm),
            fmt::format("target at theta_i = {} has bins too large for a fit: the sum of "
                        "their squares overflows a double (largest bin {:g})",
                        t.theta_i_deg,
                        *std::max_element(t.intensity.begin(), t.intensity.end())),
            "fit");
}

/// The loss and its gradient with respect to the unconstrained variables.
double loss_and_gradient(const AzimuthalModel& model, const Job& job,
                         const std::vector<double>& norms, std::span<const double> u,
                         std::span<double> grad) {
    const auto& specs = model.parameters();
    std::vector<D> x(specs.size());
    for (size_t i = 0; i < specs.size(); ++i)
        x[i] = from_unconstrained(specs[i], make_variable<MaxParameters>(u[i], int(i)));
    D loss = D(0);
    for (size_t a = 0; a < job.targets.size(); ++a) {
        std::vector<D> m = model.curve(std::span<const D>(x), int(a));
        const std::vector<double>& t = job.targets[a]->intensity;
        LOOM_DCHECK(m.size() == t.size());
        D sq = D(0);
        for (size_t j = 0; j < t.size(); ++j) sq += sqr(D(m[j] - D(t[j])));
        loss += sq / D(norms[a]);
    }
    loss /= D(double(job.targets.size()));
    for (size_t i = 0; i < grad.size(); ++i) grad[i] = loss.derivatives()[long(i)];
    return loss.value();
}

AngleFit evaluate(const AzimuthalModel& model, int angle, const FitTarget& target,
                  std::span<const double> x) {
    AngleFit f;
    f.theta_i_deg = target.theta_i_deg;
    f.theta_bins = target.theta_bins;
    f.curve = model.curve(x, angle);
    double sq = 0, norm = 0;
    for (size_t j = 0; j < f.curve.size(); ++j) {
        double d = f.curve[j] - target.intensity[j];
        sq += d * d;
        norm += sqr(target.intensity[j]);
        f.max_abs = std::max(f.max_abs, std::abs(d));
    }
    f.relative_l2 = std::sqrt(sq / norm);
    return f;
}

}  // namespace

void check_groups(const std::vector<TargetGroup>& groups, const FitOptions& options) {
    require(!groups.empty(), "nothing to fit: no targets", "fit");
    require(options.restarts >= 1 && options.restarts <= 1000,
            fmt::format("restarts = {} is outside [1, 1000]", options.restarts), "fit");
    require(
        options.adam.max_iterations >= 1 && options.adam.max_iterations <= 10000000,
        fmt::format("iterations = {} is outside [1, 1e7]", options.adam.max_iterations),
        "fit");
    const TargetGrid grid = target_grid(groups);
    for (const TargetGroup& group : groups) {
        require(!group.angles.empty(), "a target group has no angles", "fit");
        for (const FitTarget& t : group.angles)
            check_target(t, grid.bins, grid.theta_bins);
    }
}

std::vector<FitResult> fit_groups(const std::vector<TargetGroup>& groups,
                                  const FitOptions& options,
                                  const std::atomic<bool>* stop) {
    check_groups(groups, options);
    const auto [bins, theta_bins] = target_grid(groups);
    std::vector<Job> jobs;
    for (size_t g = 0; g < groups.size(); ++g) {
        if (options.joint) {
            Job job{int(g), {}};
            for (const FitTarget& t : groups[g].angles) job.targets.push_back(&t);
            jobs.push_back(std::move(job));
        } else {
            for (const FitTarget& t : groups[g].angles) jobs.push_back({int(g), {&t}});
        }
    }

    // Models and target norms per job, built once (geometry tables are shared by the
    // restarts).
    std::vector<AzimuthalModel> models;
    std::vector<std::vector<double>> norms(jobs.size());
    models.reserve(jobs.size());
    for (size_t i = 0; i < jobs.size(); ++i) {
        std::vector<AzimuthalGeometry> geometries;
        std::vector<TargetSummary> summaries;
        for (const FitTarget* t : jobs[i].targets) {
            geometries.emplace_back(t->theta_i_deg, options.eta, int(bins),
                                    options.heights);
            summaries.push_back(summarise(*t, bins, groups[jobs[i].group].sigma_a_guess));
            double norm = 0;
            for (double v : t->intensity) norm += v * v;
            norms[i].push_back(norm);
        }
        models.emplace_back(options.model, options.joint, std::move(geometries),
                            summaries, theta_bins);
        require(int(models.back().parameters().size()) <= MaxParameters,
                "model has too many parameters", "fit");
    }

    const size_t n_restarts = size_t(options.restarts);
    std::vector<Restart> restarts(jobs.size() * n_restarts);
    std::vector<char> done(restarts.size(), 0);
    ProgressBar progress("fit", restarts.size());
    parallel_for(restarts.size(), [&](std::uint64_t unit) {
        if (stop && stop->load(std::memory_order_relaxed)) return;
        const size_t job = unit / n_restarts, r = unit % n_restarts;
        const AzimuthalModel& model = models[job];
        const auto& specs = model.parameters();
        std::vector<double> u0(specs.size()), lr(specs.size());
        for (size_t i = 0; i < specs.size(); ++i) {
            u0[i] = to_unconstrained(specs[i], specs[i].initial);
            lr[i] = specs[i].learning_rate;
        }
        if (r > 0) {
            // The stream depends on the restart index only: a target's fit does not
            // depend on which other targets share the run.
            Rng rng(options.seed, r);
            for (double& x : u0) {
                double u1 = 1 - rng.uniform_double(), u2 = rng.uniform_double();
                x += options.restart_spread * std::sqrt(-2 * std::log(u1))
                     * std::cos(2 * Pi * u2);
            }
        }
        Timer timer;
        Objective objective = [&](std::span<const double> u, std::span<double> grad) {
            return loss_and_gradient(model, jobs[job], norms[job], u, grad);
        };
        restarts[unit].adam = minimize_adam(objective, u0, lr, options.adam);
        restarts[unit].seconds = timer.seconds();
        spdlog::debug("fit {} restart {}: loss {:.6g} after {} iterations{} in {:.2f} s",
                      job, r, restarts[unit].adam.loss, restarts[unit].adam.iterations,
                      restarts[unit].adam.converged ? "" : " (not converged)",
                      restarts[unit].seconds);
        done[unit] = 1;
        progress.advance();
    });
    progress.finish();

    std::vector<FitResult> results;
    for (size_t job = 0; job < jobs.size(); ++job) {
        FitResult best;
        best.loss = Infinity;
        bool finished = true;
        for (size_t r = 0; r < n_restarts; ++r) {
            size_t unit = job * n_restarts + r;
            finished = finished && done[unit];
            if (!done[unit]) continue;
            best.seconds += restarts[unit].seconds;
            if (restarts[unit].adam.loss < best.loss) {
                best.loss = restarts[unit].adam.loss;
                best.restart = int(r);
                best.iterations = restarts[unit].adam.iterations;
                best.converged = restarts[unit].adam.converged;
                best.values = restarts[unit].adam.u;
            }
        }
        if (!finished) continue;
        require(std::isfinite(best.loss),
                fmt::format("the fit of the target at theta_i = {} (sigma_a = {}) ended "
                            "with a non-finite loss in every restart",
                            jobs[job].targets[0]->theta_i_deg,
                            groups[size_t(jobs[job].group)].sigma_a),
                "fit");
        const AzimuthalModel& model = models[job];
        best.group = jobs[job].group;
        best.parameters = model.parameters();
        best.values = values(best.parameters, best.values);
        for (size_t a = 0; a < jobs[job].targets.size(); ++a)
            best.angles.push_back(
                evaluate(model, int(a), *jobs[job].targets[a], best.values));
        if (options.model == ModelKind::Thread)
            best.thread = model.thread_params(best.values);
        results.push_back(std::move(best));
    }
    return results;
}

}  // namespace loom::fit
