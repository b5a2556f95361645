#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/inverse/invert.h>
#include <loom/inverse/replay.h>

#include "support/thread_capture.h"

namespace loom::inverse {
namespace {

/// test::thread_capture's two views, images rendered by replay from \p truth at \p spp
/// samples, photo k from stream seed + 977 k: with seed 0 the very sampling a one-stage
/// inversion of seed 0 replays, whose loss is then exactly 0 at the truth.
Capture synthetic_capture(const fiber::ThreadParams<double, 3>& truth, int size, int spp,
                          std::uint64_t seed = 0, int vertices = 1) {
    Capture c = test::thread_capture(size, 2);
    for (std::size_t k = 0; k < c.photos.size(); ++k) {
        const ReplayImage r =
            record_photo(c, c.photos[k], truth, {spp, seed + 977 * k, 1, vertices});
        const auto img = replay(r, fiber::ThreadBcsdf<double, 3>(truth));
        c.photos[k].image = render::Image(size, size);
        for (std::size_t i = 0; i < img.size(); ++i)
            c.photos[k].image.pixels[i] =
                Spectrum<float, 3>(float(img[i][0]), float(img[i][1]), float(img[i][2]));
    }
    return c;
}

/// The thread BCSDF the inversion kept.
const fiber::ThreadParams<double, 3>& thread_of(const InvertResult& r) {
    return std::get<fiber::ThreadParams<double, 3>>(r.best().params);
}

/// Options that invert the thread model alone.
InvertOptions thread_options() {
    InvertOptions options;
    options.model = ModelChoice::Thread;
    return options;
}

fiber::ThreadParams<double, 3> truth() {
    fiber::ThreadParams<double, 3> t;
    t.sigma_a = Spectrum<double, 3>(0.2, 0.7, 1.6);
    t.beta_m = {0.25, 0.15, 0.35};
    t.beta_n = {0.6, 0.4, 0.3};
    t.scale.lambda = {0.25, 0.45, 0.15};
    return t;
}

// A synthetic round trip without noise: photos rendered from known parameters with the
// very sampling the inversion replays, inverted from the default initial values. The
// loss falls to almost nothing and the parameters the photos determine come back.
TEST(Invert, RecoversKnownParametersFromSyntheticPhotos) {
    const fiber::ThreadParams<double, 3> t = truth();
    const Capture c = synthetic_capture(t, 24, 8);
    InvertOptions options = thread_options();
    options.stages = {{0, 8, 600}};
    options.vertices = 1;  // direct light: the sampling does not depend on the proposal
    const InvertResult r = invert(c, options);
    ASSERT_TRUE(r.complete);
    const ModelFit& fit = r.best();
    EXPECT_LT(fit.loss, 1e-4 * fit.losses.front()) << fit.iterations << " iterations";
    const fiber::ThreadParams<double, 3>& got = thread_of(r);
    // The lobe shapes come back.
    for (std::size_t p = 0; p < 3; ++p) {
        EXPECT_NEAR(got.beta_m[p], t.beta_m[p], 0.05 * t.beta_m[p]) << "alpha_" << p;
        EXPECT_NEAR(got.beta_n[p], t.beta_n[p], 0.05 * t.beta_n[p]) << "beta_" << p;
    }
    EXPECT_NEAR(got.scale.lambda[0], t.scale.lambda[0], 0.05 * t.scale.lambda[0]);
    // Absorption and the transmitted lobes' energies trade off (lambda_p exp(-sigma_a
    // c) with c = 2 cos(gamma_t) / cos(theta_t) about 2 over the lit part of the
    // thread): their products come back, not each factor.
    for (std::size_t p = 1; p < 3; ++p)
        for (int k = 0; k < 3; ++k) {
            const double product = got.scale.lambda[p] * std::exp(-2 * got.sigma_a[k]);
            const double want = t.scale.lambda[p] * std::exp(-2 * t.sigma_a[k]);
            EXPECT_NEAR(product, want, 0.08 * want) << "lobe " << p << " channel " << k;
        }
}

// Where the photos replay exactly (loss 0 at the truth) Levenberg-Marquardt steps after
// a short Adam run go down the sigma_a-lambda valley to its end: every parameter comes
// back by itself, not only the products of the test above.
TEST(Invert, RefinementFollowsTheAbsorptionValleyToTheTruth) {
    const fiber::ThreadParams<double, 3> t = truth();
    const Capture c = synthetic_capture(t, 24, 8);
    InvertOptions options = thread_options();
    options.stages = {{0, 8, 150, 20}};
    options.vertices = 1;
    const InvertResult r = invert(c, options);
    ASSERT_TRUE(r.complete);
    const ModelFit& fit = r.best();
    EXPECT_LT(fit.loss, 1e-8 * fit.losses.front()) << fit.iterations << " evaluations";
    const fiber::ThreadParams<double, 3>& got = thread_of(r);
    for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(got.sigma_a[k], t.sigma_a[k], 0.01 * t.sigma_a[k]) << k;
    for (std::size_t p = 0; p < 3; ++p)
        EXPECT_NEAR(got.scale.lambda[p], t.scale.lambda[p], 0.01 * t.scale.lambda[p])
            << "lambda_" << p;
}

// With independent noise in the photos (rendered at other seeds), the inversion still
// reaches the noise floor: its loss is no more than twice the loss of the true
// parameters under the same sampling.
TEST(Invert, ReachesTheNoiseFloorOfNoisyPhotos) {
    const fiber::ThreadParams<double, 3> t = truth();
    const Capture c = synthetic_capture(t, 24, 32, 100);
    InvertOptions options = thread_options();
    options.stages = {{12, 8, 150}, {0, 8, 150}};
    const InvertResult r = invert(c, options);
    const double floor =
        capture_loss(c, t, options.stages.back(), options.vertices, options.seed + 1);
    EXPECT_LT(r.best().loss, 2 * floor);
    EXPECT_LT(r.best().losses.back(), r.best().losses.front());
}

TEST(Invert, StopKeepsTheBestParameters) {
    const Capture c = synthetic_capture(truth(), 16, 4);
    std::atomic<bool> stop{false};
    InvertOptions options = thread_options();
    options.stages = {{0, 4, 500}};
    options.stop = &stop;
    int calls = 0;
    options.progress = [&](const InvertStep&) {
        if (++calls == 20) stop = true;
    };
    const InvertResult r = invert(c, options);
    EXPECT_FALSE(r.complete);
    EXPECT_EQ(r.best().iterations, 20);
    EXPECT_LE(r.best().loss, r.best().losses.front());
    EXPECT_EQ(parameter_names().size(), 13u);
}

// The first evaluation of an inversion is at its initial parameters: every named
// parameter goes through the packed vector (and the attenuated lambdas through their
// absorption factor) back to its own field.
TEST(Invert, TheFirstEvaluationIsAtTheInitialParameters) {
    const Capture c = synthetic_capture(truth(), 8, 2);
    fiber::ThreadParams<double, 3> eq5 = truth();
    eq5.scale.form = fiber::ScaleForm::Eq5;
    eq5.scale.r0a = -0.3, eq5.scale.r0b = 0.2, eq5.scale.r0c = 0.25, eq5.scale.r1a = 0.5;
    eq5.scale.r2a = 0.4, eq5.scale.r2b = 6, eq5.scale.r2c = 0.05;
    for (const fiber::ThreadParams<double, 3>& initial : {truth(), eq5}) {
        InvertOptions options = thread_options();
        options.stages = {{0, 2, 1}};
        options.vertices = 1;
        options.initial = initial;
        options.scale = initial.scale.form;
        std::vector<fiber::ThreadParams<double, 3>> evaluated;
        options.progress = [&](const InvertStep& step) {
            evaluated.push_back(std::get<fiber::ThreadParams<double, 3>>(step.params));
        };
        invert(c, options);
        ASSERT_FALSE(evaluated.empty());
        const std::vector<double> want = fiber::pack(initial),
                                  got = fiber::pack(evaluated.front());
        const std::vector<std::string> names = parameter_names(initial.scale.form);
        ASSERT_EQ(got.size(), names.size());
        for (std::size_t i = 0; i < names.size(); ++i)
            EXPECT_NEAR(got[i], want[i], 1e-9) << names[i];
    }
}

// With eq. 5's scale factors the inversion moves their seven coefficients instead of the
// three lambdas (the photos here are at theta near 0, where eq. 5 reduces to constants)
// and fits the photos as well.
TEST(Invert, FitsEq5ScaleFactors) {
    const Capture c = synthetic_capture(truth(), 16, 8);
    InvertOptions options = thread_options();
    options.stages = {{0, 8, 300}};
    options.vertices = 1;
    options.scale = fiber::ScaleForm::Eq5;
    const InvertResult r = invert(c, options);
    const fiber::ThreadParams<double, 3>& got = thread_of(r);
    EXPECT_EQ(got.scale.form, fiber::ScaleForm::Eq5);
    EXPECT_EQ(parameter_names(fiber::ScaleForm::Eq5).size(), 17u);
    EXPECT_LT(r.best().loss, 1e-2 * r.best().losses.front());
    const fiber::ThreadParams<double, 3> t = truth();
    EXPECT_NEAR(got.scale(1.0)[0], t.scale.lambda[0], 0.1 * t.scale.lambda[0]);
}

TEST(Invert, BadCapturesAreRefused) {
    Capture c = synthetic_capture(truth(), 16, 2);
    c.photos[0].camera.width = 8;  // film and image disagree
    EXPECT_THROW(invert(c, {}), Error);
    Capture empty;
    EXPECT_THROW(invert(empty, {}), Error);
}

}  // namespace
}  // namespace loom::inverse
