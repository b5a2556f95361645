// Cost of the azimuthal fits of the supplement's sec. 1.3: one model-curve evaluation
// with its exact gradient, and one whole per-angle fit (4 restarts, one thread). The
// 24-configuration sweep and the joint fit are whole `loom fit` runs (BENCHMARKS.md).

#include <benchmark/benchmark.h>

#include <loom/core/parallel.h>
#include <loom/fit/fitter.h>
#include <loom/math/autodiff.h>
#include <loom/sim2d/simulation.h>

namespace {

using namespace loom;

/// A multi-fiber target like Fig. 7's (R = 10, r = 1, sigma_a = 0.05, theta_i = 0), with
/// fewer rays than the paper (the cost of a fit does not depend on the noise much).
const fit::TargetGroup& target() {
    static const fit::TargetGroup group = [] {
        sim2d::Sim2dParams p;
        p.fibers = sim2d::FiberSource::Random;
        p.fiber_radii = {1};
        p.configs = 10;
        p.rays = 200000;
        p.sigma_a = {0.05};
        p.seed = 1;
        sim2d::Sim2dRun run = sim2d::simulate(p);
        fit::TargetGroup g;
        g.fiber_radius = 1;
        g.sigma_a = 0.05;
        g.sigma_a_guess = 0.05 * 10 * run.results[0].packing_fraction;
        g.angles.push_back({0, run.results[0].intensity});
        return g;
    }();
    return group;
}

void BM_ThreadCurveWithGradient(benchmark::State& state) {
    using D = Dual<fit::MaxParameters>;
    fit::AzimuthalGeometry g(0, 1.55, 360, int(state.range(0)));
    fit::TargetSummary summary{0.6, 0.3, 0.2};
    fit::AzimuthalModel model(fit::ModelKind::Thread, false, {g}, {&summary, 1});
    std::vector<D> x;
    for (size_t i = 0; i < model.parameters().size(); ++i)
        x.push_back(
            make_variable<fit::MaxParameters>(model.parameters()[i].initial, int(i)));
    for (auto _ : state) benchmark::DoNotOptimize(model.curve(std::span<const D>(x), 0));
}
BENCHMARK(BM_ThreadCurveWithGradient)
    ->Name("fit/thread-curve+gradient/heights")
    ->Arg(1000)
    ->Unit(benchmark::kMicrosecond);

void BM_FitPerAngle(benchmark::State& state) {
    const fit::TargetGroup& group = target();
    set_thread_count(1);
    fit::FitOptions options;
    options.model = fit::ModelKind(state.range(0));
    int iterations = 0;
    for (auto _ : state) {
        std::vector<fit::FitResult> r = fit::fit_groups({group}, options);
        iterations = r.at(0).iterations;
        state.counters["rel_l2"] = r.at(0).angles.at(0).relative_l2;
    }
    state.counters["iterations"] = iterations;
    set_thread_count(0);
}
BENCHMARK(BM_FitPerAngle)
    ->Name("fit/per-angle/model")
    ->Arg(int(fit::ModelKind::Thread))
    ->Arg(int(fit::ModelKind::ZhuLike))
    ->Arg(int(fit::ModelKind::ZhuImproved))
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
