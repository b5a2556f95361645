#include <cmath>
#include <limits>
#include <utility>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/core/parallel.h>
#include <loom/fit/adam.h>
#include <loom/fit/levenberg_marquardt.h>
#include <loom/inverse/invert.h>
#include <loom/inverse/inverted_params.h>
#include <loom/inverse/photo_lighting.h>
#include <loom/inverse/targets.h>

namespace loom::inverse {

namespace {

using ThreadP = fiber::ThreadParams<double, 3>;
using ChiangP = fiber::ChiangParams<double, 3>;

/// The inverted parameter counts a model can have: with and without eta and the tilt,
/// and for the thread with either scale form. (Dual<N> needs N at compile time.)
template <typename P>
constexpr std::array<int, 8> possible_counts() {
    std::array<int, 8> counts{};
    std::size_t i = 0;
    for (const fiber::ScaleForm form :
         {fiber::ScaleForm::Constant, fiber::ScaleForm::Eq5})
        for (const bool eta : {false, true})
            for (const bool tilt : {false, true}) {
                P p;
                if constexpr (std::is_same_v<P, ThreadP>) p.scale.form = form;
                counts[i++] = inverted_count(p, ParameterChoice{eta, tilt});
            }
    return counts;
}

/// Calls \p f(std::integral_constant<int, n>{}) for \p n, one of possible_counts<P>().
template <typename P, typename F>
void with_dual_size(int n, F&& f) {
    constexpr std::array<int, 8> counts = possible_counts<P>();
    const bool found = [&]<std::size_t... I>(std::index_sequence<I...>) {
        return ((n == counts[I] && (f(std::integral_constant<int, counts[I]>{}), true))
                || ...);
    }
    (std::make_index_sequence<counts.size()>{});
    require(found, fmt::format("no inversion of {} parameters", n), "invert");
}

/// \brief The loss of model P over some targets as a function of the N unconstrained
/// variables of its inverted parameters around \p base.
template <int N, typename P>
struct Problem {
    std::vector<const Target*> targets;
    std::vector<fit::ParameterSpec> specs;
    P base;
    ParameterChoice choice;

    /// The parameters at u with d/du.
    auto dual_params(std::span<const double> u) const {
        std::vector<Dual<N>> du;
        for (int i = 0; i < N; ++i) du.push_back(make_variable<N>(u[std::size_t(i)], i));
        return params_at(specs, std::span<const Dual<N>>(du), base, choice);
    }
    P params(std::span<const double> u) const {
        return params_at(specs, u, base, choice);
    }
    /// Every chunk of every target (Target::chunks), the units of parallel work.
    std::vector<std::pair<std::size_t, std::size_t>> chunks() const {
        std::vector<std::pair<std::size_t, std::size_t>> out;
        for (std::size_t i = 0; i < targets.size(); ++i)
            for (std::size_t k = 0; k < targets[i]->chunk_count(); ++k)
                out.emplace_back(i, k);
        return out;
    }
    /// The loss and its gradient; the chunks in parallel, summed in their order (the
    /// same at any thread count).
    Dual<N> loss(std::span<const double> u) const {
        const fiber::model_of_t<decltype(dual_params(u))> model(dual_params(u));
        const auto units = chunks();
        std::vector<Dual<N>> parts(units.size());
        parallel_for(units.size(), [&](std::uint64_t j) {
            parts[j] = chunk_loss(*targets[units[j].first], units[j].second, model);
        });
        Dual<N> sum(0);
        std::vector<Dual<N>> per_target(targets.size());
        for (std::size_t i = 0; i < targets.size(); ++i)
            per_target[i] = Dual<N>(targets[i]->untouched);
        for (std::size_t j = 0; j < units.size(); ++j)
            per_target[units[j].first] += parts[j];
        for (std::size_t i = 0; i < targets.size(); ++i)
            sum += per_target[i] / targets[i]->norm;
        return sum;
    }
    fit::NormalEquations normal_equations(std::span<const double> u) const {
        const fiber::model_of_t<decltype(dual_params(u))> model(dual_params(u));
        const auto units = chunks();
        std::vector<fit::NormalEquations> parts(units.size());
        parallel_for(units.size(), [&](std::uint64_t j) {
            parts[j] = chunk_normal_equations<N>(*targets[units[j].first],
                                                 units[j].second, model);
        });
        fit::NormalEquations sum = sum_normal_equations(parts);
        for (const Target* t : targets) sum.loss += t->untouched / t->norm;
        return sum;
    }
};

/// Where a model's inversion stands; each stage starts where the previous one ended.
template <typename P>
struct ModelRun {
    const InvertOptions& options;
    P params;
    ModelFit fit;
    /// Reports an evaluation at \p params to options.progress.
    void report(int stage, int iteration, bool refinement, bool validation, double loss,
                const P& at) const {
        if (options.progress)
            options.progress({model_name(FiberParams(at)), stage, iteration, refinement,
                              validation, loss, at});
    }
    bool stop_requested() const { return options.stop && options.stop->load(); }
};

/// Levenberg-Marquardt on \p problem from \p u0, at most \p evaluations; each evaluation
/// reported as (stage, a running iteration count, refinement).
template <int N, typename P>
fit::LevenbergMarquardtResult refine(const Problem<N, P>& problem, std::vector<double> u0,
                                     int evaluations, ModelRun<P>& run, int stage,
                                     int& iteration, bool validation) {
    fit::LeastSquares least_squares = [&](std::span<const double> u) {
        fit::NormalEquations sum = problem.normal_equations(u);
        if (!validation) run.fit.losses.push_back(sum.loss);
        run.report(stage, iteration++, true, validation, sum.loss, problem.params(u));
        return sum;
    };
    fit::LevenbergMarquardtOptions lm;
    lm.max_evaluations = evaluations;
    lm.stop = [&] { return run.stop_requested(); };
    return fit::minimize_levenberg_marquardt(least_squares, std::move(u0), lm);
}

/// One stage: Adam, then the refinement; updates \p run's params, loss and losses.
/// Returns the unconstrained point of the stage's best.
template <int N, typename P>
std::vector<double> run_stage(const Problem<N, P>& problem, const InvertStage& stage,
                              int index, ModelRun<P>& run) {
    const std::vector<double> u0 = unconstrained_start(problem.specs);
    std::vector<double> rates;
    for (const fit::ParameterSpec& p : problem.specs) rates.push_back(p.learning_rate);
    int iteration = 0;
    bool stopped = false;
    std::vector<double> best_u = u0;
    double best_loss = Infinity;
    fit::Objective objective = [&](std::span<const double> u, std::span<double> grad) {
        // After a stop request Adam sees a flat objective and ends on its plateau test.
        if (stopped || run.stop_requested()) {
            stopped = true;
            std::fill(grad.begin(), grad.end(), 0.0);
            return best_loss;
        }
        const Dual<N> loss = problem.loss(u);
        for (int i = 0; i < N; ++i) grad[std::size_t(i)] = loss.derivatives()[i];
        if (loss.value() < best_loss) {
            best_loss = loss.value();
            best_u.assign(u.begin(), u.end());
        }
        run.fit.losses.push_back(loss.value());
        run.report(index, iteration++, false, false, loss.value(), problem.params(u));
        return loss.value();
    };
    fit::AdamOptions adam;
    adam.max_iterations = stage.iterations;
    adam.patience = 30;
    fit::AdamResult r = fit::minimize_adam(objective, u0, rates, adam);
    if (stopped) r.u = best_u, r.loss = best_loss;
    if (!stopped && stage.refinements > 0) {
        // Starts with an evaluation at r.u: its best is never worse than Adam's.
        const fit::LevenbergMarquardtResult polished =
            refine(problem, r.u, stage.refinements, run, index, iteration, false);
        stopped = run.stop_requested();
        if (polished.loss < r.loss) r.u = polished.u, r.loss = polished.loss;
    }
    run.fit.iterations += iteration;
    run.params = problem.params(r.u);
    run.fit.loss = r.loss;
    run.fit.complete = !stopped;
    return r.u;
}

/// The standard errors and loose directions of \p problem's parameters at \p u.
template <int N, typename P>
Uncertainty uncertainty_at(const Problem<N, P>& problem, std::span<const double> u) {
    const fit::NormalEquations normal = problem.normal_equations(u);
    const auto p = problem.dual_params(u);
    std::vector<double> x, dx_du;
    for (const Dual<N>& v : inverted_values(p, problem.choice)) {
        x.push_back(v.value());
        for (int k = 0; k < N; ++k) dx_du.push_back(v.derivatives()[k]);
    }
    return uncertainty(normal, problem.specs, x, dx_du);
}

/// Each training photo refitted without it from \p u (the fit on all photos; at most
/// options.validation_refinements Levenberg-Marquardt evaluations) and compared with the
/// refit: how well the model predicts a view it was not fitted to. (A direction only
/// the held-back photo determines keeps its value from the full fit.)
template <int N, typename P>
std::vector<ViewError> rotation_errors(const Problem<N, P>& problem,
                                       std::span<const double> u,
                                       const std::vector<Photo>& photos, int stage,
                                       ModelRun<P>& run) {
    std::vector<ViewError> errors;
    int iteration = 0;
    for (std::size_t i = 0; i < problem.targets.size() && !run.stop_requested(); ++i) {
        Problem<N, P> without = problem;
        without.targets.erase(without.targets.begin() + std::ptrdiff_t(i));
        const fit::LevenbergMarquardtResult r =
            refine(without, {u.begin(), u.end()}, run.options.validation_refinements, run,
                   stage, iteration, true);
        errors.push_back({photos[i].name, std::sqrt(target_loss(*problem.targets[i],
                                                                without.params(r.u)))});
    }
    return errors;
}

/// The options' starting point for model P.
template <typename P>
P initial_params(const InvertOptions& options) {
    if constexpr (std::is_same_v<P, ThreadP>)
        return with_scale_form(options.initial, options.scale);
    else
        return options.initial_chiang;
}

/// The stages of model P.
template <typename P>
const std::vector<InvertStage>& stages_of(const InvertOptions& options) {
    if constexpr (std::is_same_v<P, ThreadP>)
        return options.stages;
    else
        return options.chiang_stages;
}

/// One model's inversion (stages, uncertainty, validation).
template <typename P>
ModelFit invert_model(const Capture& capture, const InvertOptions& options,
                      bool rotation) {
    ModelRun<P> run{options, initial_params<P>(options), {}};
    const ParameterChoice choice{options.free_eta, options.free_tilt};
    const int n = inverted_count(run.params, choice);
    with_dual_size<P>(n, [&](auto size) {
        constexpr int N = decltype(size)::value;
        Problem<N, P> problem;
        problem.choice = choice;
        std::vector<Target> targets;
        std::vector<double> u;
        const std::vector<InvertStage>& stages = stages_of<P>(options);
        for (std::size_t s = 0; s < stages.size() && run.fit.complete; ++s) {
            const InvertStage& stage = stages[s];
            // Each stage's bounce directions are proposed from its starting parameters.
            targets =
                make_targets(capture, capture.photos, fiber::make_bcsdf(run.params),
                             stage.size, stage.spp, options.vertices, options.seed + s);
            problem.targets.clear();
            for (const Target& t : targets) problem.targets.push_back(&t);
            problem.specs = parameter_specs(run.params, choice);
            problem.base = run.params;
            u = run_stage(problem, stage, int(s), run);
        }
        if (!run.fit.complete) return;
        run.fit.uncertainty = uncertainty_at(problem, u);
        const int last = int(stages.size()) - 1;
        if (options.heldout) {
            const InvertStage& stage = stages.back();
            const std::vector<Target> held = make_targets(
                *options.heldout, options.heldout->photos, fiber::make_bcsdf(run.params),
                stage.size, std::max(stage.spp, 64), options.vertices,
                options.seed + 5000);
            for (std::size_t i = 0; i < held.size(); ++i)
                run.fit.validation.push_back(
                    {options.heldout->photos[i].name,
                     std::sqrt(target_loss(held[i], run.params))});
        } else if (rotation && targets.size() >= 2) {
            run.fit.validation = rotation_errors(problem, u, capture.photos, last, run);
            run.fit.rotation = true;
            run.fit.complete = !run.stop_requested();
        }
    });
    run.fit.params = run.params;
    return run.fit;
}

/// What the photos' lighting and the fit's loose directions leave undetermined.
std::vector<std::string> warnings(const Capture& capture, const ModelFit& fit) {
    std::vector<std::string> out;
    const ThreadAxis axis = thread_axis(capture.thread);
    bool backlit = false;
    for (const Photo& p : capture.photos) backlit = backlit || is_backlit(axis, p);
    if (!backlit)
        out.push_back(
            "no backlit photo: TT absorption is not determined; add a photo lit from "
            "behind");
    for (const LooseDirection& d : fit.uncertainty.loose)
        out.push_back(fmt::format("the photos do not determine {} ({})", d.describe(),
                                  model_name(fit.params)));
    return out;
}

}  // namespace

std::string_view model_name(const FiberParams& params) {
    return std::holds_alternative<ThreadP>(params) ? "thread" : "chiang";
}

render::Material fiber_material(const FiberParams& params) {
    return std::visit(
        [](const auto& p) {
            return render::Material{render::FiberMaterial{fiber::make_bcsdf(p)}};
        },
        params);
}

std::string_view model_choice_name(ModelChoice choice) {
    switch (choice) {
        case ModelChoice::Thread:
            return "thread";
        case ModelChoice::Chiang:
            return "chiang";
        case ModelChoice::Auto:
            return "auto";
    }
    return "auto";
}

ModelChoice parse_model_choice(std::string_view name) {
    for (ModelChoice c : {ModelChoice::Thread, ModelChoice::Chiang, ModelChoice::Auto})
        if (model_choice_name(c) == name) return c;
    throw Error(fmt::format("unknown model '{}' (expected thread, chiang or auto)", name),
                "invert");
}

double ModelFit::validation_error() const {
    if (validation.empty()) return std::numeric_limits<double>::quiet_NaN();
    double sum = 0;
    for (const ViewError& v : validation) sum += v.relative_rms;
    return sum / double(validation.size());
}

std::vector<std::string> parameter_names(fiber::ScaleForm form) {
    return fiber::parameter_names(with_scale_form(ThreadP{}, form));
}

double capture_loss(const Capture& capture, const FiberParams& params,
                    const InvertStage& stage, int vertices, std::uint64_t seed) {
    const fiber::Bcsdf proposal =
        std::visit([](const auto& p) { return fiber::make_bcsdf(p); }, params);
    double loss = 0;
    for (const Target& t : make_targets(capture, capture.photos, proposal, stage.size,
                                        stage.spp, vertices, seed))
        loss += std::visit([&](const auto& p) { return target_loss(t, p); }, params);
    return loss;
}

InvertResult invert(const Capture& capture, const InvertOptions& options) {
    require(!capture.photos.empty(), "the capture has no photos", "invert");
    for (const std::vector<InvertStage>* stages :
         {&options.stages, &options.chiang_stages}) {
        require(!stages->empty(), "no inversion stages", "invert");
        for (const InvertStage& stage : *stages)
            require(stage.iterations >= 1 && stage.iterations <= 100000,
                    "stage iterations must be in [1, 100000]", "invert");
    }
    if (options.heldout)
        require(!options.heldout->photos.empty(), "the held-out capture has no photos",
                "invert");
    InvertResult result;
    const bool automatic = options.model == ModelChoice::Auto;
    if (options.model != ModelChoice::Chiang)
        result.fits.push_back(invert_model<ThreadP>(capture, options, automatic));
    if (options.model == ModelChoice::Chiang
        || (automatic && result.fits.back().complete))
        result.fits.push_back(invert_model<ChiangP>(capture, options, automatic));
    result.complete = result.fits.back().complete;
    if (automatic && result.fits.size() == 2 && result.complete) {
        const double a = result.fits[0].validation_error(),
                     b = result.fits[1].validation_error();
        // Without validation photos (one photo, no heldout) the training losses decide.
        result.chosen = std::isnan(a) || std::isnan(b)
                            ? (result.fits[1].loss < result.fits[0].loss ? 1 : 0)
                            : (b < a ? 1 : 0);
    } else {
        result.chosen = result.fits.size() - 1;
    }
    if (result.complete) result.warnings = warnings(capture, result.best());
    return result;
}

}  // namespace loom::inverse
