// Rays per second of the 2D cross-section tracer, one thread, at the packings of the
// supplement's Fig. 5 (R = 10, d = 0.05, M = 20000). Six sigma_a are tallied per ray in a
// real run; here only the trace is timed (bench/BENCHMARKS.md has the whole-run numbers).

#include <algorithm>
#include <vector>

#include <benchmark/benchmark.h>

#include <loom/sim2d/circle_grid.h>
#include <loom/sim2d/lane_tracer.h>
#include <loom/sim2d/rough_tracer.h>
#include <loom/sim2d/tracer.h>

#include "sim2d_yardstick.h"

namespace {

using namespace loom;

/// The packing of fiber radius r at R = 10 (Fig. 5's settings); r >= 10: the single
/// circle.
sim2d::CrossSection section(double r) {
    Rng pack_rng(7, 0);
    return r >= 10 ? sim2d::single_circle(10)
                   : sim2d::random_packing({10, r, 0.05, 20000}, pack_rng);
}

/// The fiber radii every tracer is timed at, in tenths (100: the single circle).
void fiber_radii(benchmark::internal::Benchmark* b) {
    for (int r : {4, 5, 10, 20, 40, 100}) b->Arg(r);
}
/// Those of them whose sections have per-ray fiber lists (over 32 fibers).
void listed_fiber_radii(benchmark::internal::Benchmark* b) {
    for (int r : {4, 5, 10}) b->Arg(r);
}

/// The (fiber radius in tenths, GGX alpha in thousandths) sim3d is timed at.
void rough_cases(benchmark::internal::Benchmark* b) {
    for (int r : {5, 10, 20, 40, 100}) b->Args({r, 100});
    b->Args({10, 0});
}

/// Times \p trace(y, rng) over rays stratified across the thread's diameter and reports
/// the chords per ray.
template <typename Trace>
void time_rays(benchmark::State& state, const Trace& trace) {
    Rng rng(1, 0);
    long long interactions = 0, i = 0;
    for (auto _ : state) {
        float y = -10 + 20 * float((double(i++ % 1000003) + 0.5) / 1000003);
        auto path = trace(y, rng);
        interactions += path.chords;
        benchmark::DoNotOptimize(path);
    }
    state.SetItemsProcessed(state.iterations());
    state.counters["chords/ray"] = double(interactions) / double(state.iterations());
}

/// The 2D trace (loom sim2d); the argument is r in tenths.
void BM_Sim2dTrace(benchmark::State& state) {
    sim2d::CrossSection cs = section(double(state.range(0)) / 10);
    sim2d::CircleGrid grid(cs);
    sim2d::Optics optics(1.55, 0);
    time_rays(state,
              [&](float y, Rng& rng) { return trace_ray(grid, optics, y, rng, 1000); });
    state.counters["fibers"] = double(cs.fibers.size());
    state.counters["grid"] = grid.resolution();
    state.counters["block_fill"] = grid.block_fill();
}
BENCHMARK(BM_Sim2dTrace)->Name("sim2d/trace/r")->Apply(fiber_radii);

/// The yardstick (sim2d_yardstick.h: plain scalar double precision) on the same packings
/// and rays; the argument is r in tenths.
void BM_Sim2dYardstick(benchmark::State& state) {
    const bench::YardstickTracer tracer(section(double(state.range(0)) / 10));
    struct Path {
        int chords;
    };
    time_rays(state,
              [&](float y, Rng& rng) { return Path{std::max(0, tracer.trace(y, rng))}; });
}
BENCHMARK(BM_Sim2dYardstick)->Name("sim2d/yardstick/r")->Apply(fiber_radii);

/// Times \p trace(rays, out) of the lane tracer over 4096 rays per call, the rays
/// stratified as in time_rays, each with its key.
template <typename Path, typename Trace>
void time_lanes(benchmark::State& state, const Trace& trace) {
    constexpr std::size_t n = 4096;
    std::vector<sim2d::LaneRay> rays(n);
    std::vector<Path> out(n);
    Rng rng(1, 0);
    long long i = 0, chords = 0;
    for (auto _ : state) {
        for (sim2d::LaneRay& r : rays) {
            r.y = -10 + 20 * float((double(i++ % 1000003) + 0.5) / 1000003);
            r.key_lo = rng.next_u32();
            r.key_hi = rng.next_u32();
        }
        trace(rays.data(), n, out.data());
        for (const Path& p : out) chords += p.chords;
        benchmark::DoNotOptimize(out.data());
    }
    state.SetItemsProcessed(state.iterations() * std::int64_t(n));
    state.counters["chords/ray"] = double(chords) / double(state.iterations() * n);
    state.counters["avx2"] = sim2d::LaneTracer::uses_avx2();
}

/// The lane tracer (8 rays per SIMD register) on the same packings; the argument is r
/// in tenths.
template <sim2d::LaneTracer::Query query>
void BM_Sim2dLanes(benchmark::State& state) {
    sim2d::CrossSection cs = section(double(state.range(0)) / 10);
    sim2d::CircleGrid grid(cs);
    sim2d::LaneTracer lanes(grid, query);
    sim2d::Optics optics(1.55, 0);
    time_lanes<sim2d::RayPath>(
        state, [&](const sim2d::LaneRay* rays, std::size_t n, sim2d::RayPath* out) {
            lanes.trace(optics, rays, n, out, 1000);
        });
}
BENCHMARK(BM_Sim2dLanes<sim2d::LaneTracer::Query::Lists>)
    ->Name("sim2d/lanes/r")
    ->Apply(fiber_radii);
// The same with every fiber tested in all lanes (the query before per-ray lists), where
// the sections have lists (over 32 fibers).
BENCHMARK(BM_Sim2dLanes<sim2d::LaneTracer::Query::AllLanes>)
    ->Name("sim2d/lanes_all_fibers/r")
    ->Apply(listed_fiber_radii);

/// The 3D trace through rough fibers (loom sim3d) at the same packings, theta_i = 0;
/// the second argument is the GGX roughness in thousandths.
void BM_Sim3dTrace(benchmark::State& state) {
    sim2d::CrossSection cs = section(double(state.range(0)) / 10);
    sim2d::CircleGrid grid(cs);
    sim2d::RoughOptics optics(1.55, 0, double(state.range(1)) / 1000);
    time_rays(state, [&](float y, Rng& rng) {
        return trace_rough_ray(grid, optics, y, rng, 1000);
    });
}
/// The lane tracer through rough fibers, as BM_Sim2dLanes.
template <sim2d::LaneTracer::Query query>
void BM_Sim3dLanes(benchmark::State& state) {
    sim2d::CrossSection cs = section(double(state.range(0)) / 10);
    sim2d::CircleGrid grid(cs);
    sim2d::LaneTracer lanes(grid, query);
    sim2d::RoughOptics optics(1.55, 0, double(state.range(1)) / 1000);
    time_lanes<sim2d::RoughRayPath>(
        state, [&](const sim2d::LaneRay* rays, std::size_t n, sim2d::RoughRayPath* out) {
            lanes.trace_rough(optics, rays, n, out, 1000);
        });
}
BENCHMARK(BM_Sim3dLanes<sim2d::LaneTracer::Query::Lists>)
    ->Name("sim3d/lanes/r/alpha")
    ->Apply(rough_cases);
BENCHMARK(BM_Sim3dLanes<sim2d::LaneTracer::Query::AllLanes>)
    ->Name("sim3d/lanes_all_fibers/r/alpha")
    ->Args({5, 100})
    ->Args({10, 100});

BENCHMARK(BM_Sim3dTrace)->Name("sim3d/trace/r/alpha")->Apply(rough_cases);

}  // namespace
