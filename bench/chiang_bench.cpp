// Per-call cost of the Chiang fiber BCSDF: eval and sample, one channel ("float") and
// RGB, at Loom's Float precision. Inputs are drawn up front so the RNG is not timed.

#include <vector>

#include <benchmark/benchmark.h>

#include <loom/core/rng.h>
#include <loom/fiber/chiang.h>
#include <loom/math/sampling.h>

namespace {

using namespace loom;

struct Query {
    Float h, uc;
    Vec3f wo, wi;
    Point2f u;
};

const std::vector<Query>& queries() {
    static const std::vector<Query> q = [] {
        std::vector<Query> v(4096);
        Rng rng(1, 0);
        for (Query& x : v) {
            auto u2 = [&] { return Point2f{rng.uniform_float(), rng.uniform_float()}; };
            x = {2 * rng.uniform_float() - 1, rng.uniform_float(),
                 sample_uniform_sphere(u2()), sample_uniform_sphere(u2()), u2()};
        }
        return v;
    }();
    return q;
}

template <int N>
fiber::ChiangBcsdf<Float, N> model() {
    fiber::ChiangParams<Float, N> p;
    p.sigma_a = Spectrum<Float, N>(Float(0.5));
    return fiber::ChiangBcsdf<Float, N>(p);
}

/// Times \p op(model, query) over the fixed query set.
template <int N, typename Op>
void run(benchmark::State& state, const Op& op) {
    auto c = model<N>();
    const auto& q = queries();
    std::size_t i = 0;
    for (auto _ : state) benchmark::DoNotOptimize(op(c, q[i++ & 4095]));
    state.SetItemsProcessed(state.iterations());
}

template <int N>
void BM_ChiangEval(benchmark::State& state) {
    run<N>(state, [](const auto& c, const Query& x) { return c.eval(x.h, x.wo, x.wi); });
}

template <int N>
void BM_ChiangSample(benchmark::State& state) {
    run<N>(state,
           [](const auto& c, const Query& x) { return c.sample(x.h, x.wo, x.uc, x.u); });
}

template <int N>
void BM_ChiangPdf(benchmark::State& state) {
    run<N>(state, [](const auto& c, const Query& x) { return c.pdf(x.h, x.wo, x.wi); });
}

BENCHMARK(BM_ChiangEval<1>)->Name("chiang/eval/float");
BENCHMARK(BM_ChiangEval<3>)->Name("chiang/eval/rgb");
BENCHMARK(BM_ChiangSample<1>)->Name("chiang/sample/float");
BENCHMARK(BM_ChiangSample<3>)->Name("chiang/sample/rgb");
BENCHMARK(BM_ChiangPdf<3>)->Name("chiang/pdf/rgb");

}  // namespace
