#include <cmath>

#include <gtest/gtest.h>

#include <loom/inverse/replay.h>
#include <loom/math/autodiff.h>
#include <loom/render/path_tracer.h>

#include "support/thread_capture.h"

namespace loom::inverse {
namespace {

/// The thread seen from the front (test::thread_capture's view 0).
Capture test_capture(int size = 24) {
    return test::thread_capture(size, 1);
}

fiber::ThreadParams<double, 3> test_params() {
    fiber::ThreadParams<double, 3> t;
    t.sigma_a = Spectrum<double, 3>(0.3, 0.8, 1.5);
    t.beta_m = {0.3, 0.2, 0.4};
    t.beta_n = {0.5, 0.4, 0.3};
    t.scale.lambda = {0.3, 0.4, 0.2};
    return t;
}

// The replayed image is the direct-lighting render of the path tracer (max_depth 2) of
// the same thread: same expectation, computed independently.
TEST(Replay, MatchesThePathTracersDirectLighting) {
    const Capture c = test_capture();
    const ReplayImage r = record_photo(c, c.photos[0], test_params(),
                                       {.spp = 64, .seed = 1, .vertices = 1});
    const fiber::ThreadBcsdf<float, 3> model(fiber::cast_params<float>(test_params()));
    const std::vector<Spectrum<float, 3>> img = replay(r, model);

    render::Scene s;
    s.camera = c.photos[0].camera;
    s.spp = 256;
    s.max_depth = 2;
    s.materials.push_back(render::FiberMaterial{model});
    s.shapes.push_back({c.thread, 0, RGB(0)});
    s.lights = c.photos[0].lights;
    const render::Image ref = render::render(s, {.seed = 2, .progress = false}).image;
    double a = 0, b = 0;
    for (std::size_t i = 0; i < img.size(); ++i)
        for (int k = 0; k < 3; ++k) {
            a += img[i][k];
            b += ref.pixels[i][k];
        }
    EXPECT_GT(r.records.size(), 1000u);
    EXPECT_NEAR(a / b, 1, 0.02);
}

/// Sum over pixels and channels of \p capture's first photo rendered by the path tracer
/// with \p params and \p max_depth (Mitsuba's: 2 is direct light only).
double path_traced_sum(const Capture& c, const fiber::ThreadParams<double, 3>& params,
                       int max_depth, int spp) {
    render::Scene s;
    s.camera = c.photos[0].camera;
    s.spp = spp;
    s.max_depth = max_depth;
    s.materials.push_back(render::FiberMaterial{
        fiber::ThreadBcsdf<float, 3>(fiber::cast_params<float>(params))});
    s.shapes.push_back({c.thread, 0, RGB(0)});
    s.lights = c.photos[0].lights;
    const render::Image img = render::render(s, {.seed = 2, .progress = false}).image;
    double sum = 0;
    for (const auto& p : img.pixels) sum += double(p[0]) + double(p[1]) + double(p[2]);
    return sum;
}

double replayed_sum(const ReplayImage& r, const fiber::ThreadParams<double, 3>& params) {
    double sum = 0;
    for (const auto& p : replay(r, fiber::ThreadBcsdf<double, 3>(params)))
        sum += p[0] + p[1] + p[2];
    return sum;
}

/// A bright thread (little absorption, strong transmission): much of its light has
/// scattered between the plies.
fiber::ThreadParams<double, 3> bright_params() {
    fiber::ThreadParams<double, 3> t = test_params();
    t.sigma_a = Spectrum<double, 3>(0.02, 0.1, 0.3);
    t.scale.lambda = {0.3, 0.6, 0.1};
    return t;
}

// Paths with bounces between plies: the replay at 4 scattering events has the path
// tracer's expectation at max_depth 5, and that light is a sizeable part of the image.
TEST(Replay, MatchesThePathTracerWithInterPlyBounces) {
    const Capture c = test_capture();
    const fiber::ThreadParams<double, 3> t = bright_params();
    const ReplayImage r =
        record_photo(c, c.photos[0], t, {.spp = 64, .seed = 1, .vertices = 4});
    const double replayed = replayed_sum(r, t);
    EXPECT_NEAR(replayed / path_traced_sum(c, t, 5, 1024), 1, 0.02);
    const ReplayImage direct =
        record_photo(c, c.photos[0], t, {.spp = 64, .seed = 1, .vertices = 1});
    EXPECT_LT(replayed_sum(direct, t), 0.9 * replayed);
}

// The bounce directions come from a fixed proposal, with its density divided out: the
// replay stays unbiased for parameters far from the ones it was recorded with.
TEST(Replay, StaysUnbiasedAwayFromTheProposal) {
    const Capture c = test_capture();
    const fiber::ThreadParams<double, 3> recorded = test_params(), t = bright_params();
    const ReplayImage r =
        record_photo(c, c.photos[0], recorded, {.spp = 64, .seed = 4, .vertices = 4});
    EXPECT_NEAR(replayed_sum(r, t) / path_traced_sum(c, t, 5, 1024), 1, 0.03);
}

// With the sampling held fixed, the image is a smooth function of the parameters, and
// Dual numbers give its exact derivatives: against central differences of the replay.
TEST(Replay, GradientsMatchFiniteDifferences) {
    const Capture c = test_capture(12);
    const ReplayImage r =
        record_photo(c, c.photos[0], test_params(), {.spp = 8, .seed = 3, .vertices = 3});
    using D = Dual<12>;
    const fiber::ThreadParams<double, 3> p = test_params();
    auto with = [&](const fiber::ThreadParams<double, 3>& q) {
        const std::vector<Spectrum<double, 3>> img =
            replay(r, fiber::ThreadBcsdf<double, 3>(q));
        double sum = 0;  // a loss-like functional: weighted sum of squares
        for (std::size_t i = 0; i < img.size(); ++i)
            for (int k = 0; k < 3; ++k)
                sum += (1 + 0.1 * double(k)) * img[i][k] * img[i][k];
        return sum;
    };
    fiber::ThreadParams<D, 3> dp = fiber::cast_params<D>(p);
    int index = 0;
    for (int k = 0; k < 3; ++k) dp.sigma_a[k] = make_variable<12>(p.sigma_a[k], index++);
    for (int k = 0; k < 3; ++k) dp.beta_m[k] = make_variable<12>(p.beta_m[k], index++);
    for (int k = 0; k < 3; ++k) dp.beta_n[k] = make_variable<12>(p.beta_n[k], index++);
    for (int k = 0; k < 3; ++k)
        dp.scale.lambda[k] = make_variable<12>(p.scale.lambda[k], index++);
    const std::vector<Spectrum<D, 3>> img = replay(r, fiber::ThreadBcsdf<D, 3>(dp));
    D sum(0);
    for (std::size_t i = 0; i < img.size(); ++i)
        for (int k = 0; k < 3; ++k) sum += D(1 + 0.1 * double(k)) * img[i][k] * img[i][k];
    for (int v = 0; v < 12; ++v) {
        fiber::ThreadParams<double, 3> plus = p, minus = p;
        const double h = 1e-5;
        auto shift = [&](fiber::ThreadParams<double, 3>& q, double s) {
            const int group = v / 3, k = v % 3;
            if (group == 0) q.sigma_a[k] += s;
            if (group == 1) q.beta_m[std::size_t(k)] += s;
            if (group == 2) q.beta_n[std::size_t(k)] += s;
            if (group == 3) q.scale.lambda[std::size_t(k)] += s;
        };
        shift(plus, h);
        shift(minus, -h);
        const double fd = (with(plus) - with(minus)) / (2 * h);
        EXPECT_NEAR(sum.derivatives()[v], fd, 1e-4 * (std::abs(fd) + 1e-3))
            << "parameter " << v;
    }
}

}  // namespace
}  // namespace loom::inverse
