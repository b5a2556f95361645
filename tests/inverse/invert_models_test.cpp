// The inversion of either fiber model and the choice between them (inverse/invert.h):
// a Chiang fiber recovered from its photos, auto's choice by validation, held-out views,
// and the warning about a capture without a backlit photo.

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/inverse/invert.h>
#include <loom/inverse/replay.h>

#include "support/thread_capture.h"

namespace loom::inverse {
namespace {

using ChiangP = fiber::ChiangParams<double, 3>;

/// test::thread_capture's \p views, images replayed from \p truth (one scattering event,
/// spp samples, photo k from stream 977 k: the sampling of a one-stage inversion of seed
/// 0, whose loss is then exactly 0 at the truth), scaled by \p gain.
template <typename P>
Capture replayed_capture(const P& truth, int size, int views, int spp, float gain = 1) {
    Capture c = test::thread_capture(size, views);
    for (std::size_t k = 0; k < c.photos.size(); ++k) {
        const ReplayImage r = record_photo(c, c.photos[k], truth, {spp, 977 * k, 1, 1});
        const auto img = replay(r, fiber::model_of_t<P>(truth));
        c.photos[k].image = render::Image(size, size);
        for (std::size_t i = 0; i < img.size(); ++i)
            c.photos[k].image.pixels[i] =
                RGB(float(img[i][0]), float(img[i][1]), float(img[i][2])) * gain;
    }
    return c;
}

ChiangP chiang_truth() {
    ChiangP c;
    c.sigma_a = Spectrum<double, 3>(0.3, 0.7, 1.4);
    c.beta_m = 0.22;
    c.beta_n = 0.45;
    c.alpha = 3;
    return c;
}

InvertOptions quick_options(ModelChoice model) {
    InvertOptions options;
    options.model = model;
    options.stages = options.chiang_stages = {{0, 8, 150, 15}};
    options.vertices = 1;
    return options;
}

// Photos of a Chiang fiber, replayed exactly: the chiang inversion recovers its
// absorption, both roughnesses and the cuticle tilt, and finds them well determined.
TEST(InvertModels, RecoversAChiangFiber) {
    const ChiangP t = chiang_truth();
    const Capture c = replayed_capture(t, 24, 3, 8);
    const InvertResult r = invert(c, quick_options(ModelChoice::Chiang));
    ASSERT_TRUE(r.complete);
    ASSERT_EQ(r.fits.size(), 1u);
    const ChiangP& got = std::get<ChiangP>(r.best().params);
    for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(got.sigma_a[k], t.sigma_a[k], 0.02 * t.sigma_a[k]) << k;
    EXPECT_NEAR(got.beta_m, t.beta_m, 0.005);
    EXPECT_NEAR(got.beta_n, t.beta_n, 0.005);
    EXPECT_NEAR(got.alpha, t.alpha, 0.1);
    EXPECT_NEAR(got.eta, t.eta, 1e-12);  // fixed
    // Six parameters, each with a standard error far below its value.
    ASSERT_EQ(r.best().uncertainty.parameters.size(), 6u);
    for (const ParameterError& e : r.best().uncertainty.parameters)
        EXPECT_LT(e.standard_error, 0.05 * std::max(std::abs(e.value), 1.0)) << e.name;
}

// With free_eta the index is inverted too (seven parameters), and comes back.
TEST(InvertModels, FreeEtaInvertsTheIndex) {
    ChiangP t = chiang_truth();
    t.eta = 1.6;
    const Capture c = replayed_capture(t, 24, 3, 8);
    InvertOptions options = quick_options(ModelChoice::Chiang);
    options.free_eta = true;
    options.chiang_stages = {{0, 8, 200, 20}};
    const InvertResult r = invert(c, options);
    const ChiangP& got = std::get<ChiangP>(r.best().params);
    EXPECT_EQ(r.best().uncertainty.parameters.size(), 7u);
    EXPECT_NEAR(got.eta, 1.6, 0.01);
}

// With the tilt held, five parameters move and the tilt stays at its initial 0.
TEST(InvertModels, HeldTiltStaysAtZero) {
    const Capture c = replayed_capture(chiang_truth(), 16, 2, 4);
    InvertOptions options = quick_options(ModelChoice::Chiang);
    options.free_tilt = false;
    options.chiang_stages = {{0, 4, 20, 2}};
    const InvertResult r = invert(c, options);
    EXPECT_EQ(std::get<ChiangP>(r.best().params).alpha, 0.0);
    EXPECT_EQ(r.best().uncertainty.parameters.size(), 5u);
}

// auto fits both models and keeps the one that predicts the photos it was not fitted to
// (each refitted without one photo in turn): for photos of a Chiang fiber, chiang. The
// chiang fit within auto is the chiang fit alone.
TEST(InvertModels, AutoKeepsTheModelThatValidatesBetter) {
    const Capture c = replayed_capture(chiang_truth(), 24, 3, 8);
    InvertOptions options = quick_options(ModelChoice::Auto);
    const InvertResult r = invert(c, options);
    ASSERT_TRUE(r.complete);
    ASSERT_EQ(r.fits.size(), 2u);
    EXPECT_EQ(model_name(r.fits[0].params), "thread");
    EXPECT_EQ(model_name(r.fits[1].params), "chiang");
    for (const ModelFit& f : r.fits) {
        EXPECT_TRUE(f.rotation);
        ASSERT_EQ(f.validation.size(), c.photos.size());
        EXPECT_EQ(f.validation[1].name, c.photos[1].name);
    }
    EXPECT_EQ(r.chosen, 1u);
    EXPECT_LT(r.fits[1].validation_error(), r.fits[0].validation_error());
    const InvertResult alone = invert(c, quick_options(ModelChoice::Chiang));
    EXPECT_EQ(fiber::pack(std::get<ChiangP>(alone.best().params)),
              fiber::pack(std::get<ChiangP>(r.fits[1].params)));
}

// Held-out photos validate each model: one error per view. Photos 1.5 times brighter
// than the fitted fiber are off by 0.5 / 1.5 of themselves (plus a little noise: the
// held-out photo has 256 samples per pixel, the validation's replay 64).
TEST(InvertModels, HeldOutViewsValidateTheFit) {
    const ChiangP t = chiang_truth();
    const Capture c = replayed_capture(t, 24, 2, 8);
    Capture brighter = replayed_capture(t, 24, 3, 256, 1.5f);
    brighter.photos.erase(brighter.photos.begin(), brighter.photos.begin() + 2);
    InvertOptions options = quick_options(ModelChoice::Chiang);
    options.heldout = &brighter;
    const InvertResult r = invert(c, options);
    ASSERT_EQ(r.best().validation.size(), 1u);
    EXPECT_FALSE(r.best().rotation);
    EXPECT_EQ(r.best().validation[0].name, "view2");
    EXPECT_NEAR(r.best().validation[0].relative_rms, 1.0 / 3.0, 0.03);
}

// The warning about the missing backlit view appears exactly when no training photo is
// lit from behind.
TEST(InvertModels, WarnsExactlyWhenNoPhotoIsBacklit) {
    Capture c = replayed_capture(chiang_truth(), 16, 2, 2);
    InvertOptions options = quick_options(ModelChoice::Chiang);
    options.chiang_stages = {{0, 2, 2}};
    const auto warned = [&](const Capture& capture) {
        for (const std::string& w : invert(capture, options).warnings)
            if (w.find("no backlit photo") != std::string::npos) return true;
        return false;
    };
    EXPECT_TRUE(warned(c));
    // The light of view 1 moved behind the thread, seen from its camera.
    c.photos[1].lights = {
        render::PointLight{{0, -3 * std::sin(0.9f), -3 * std::cos(0.9f)}, RGB(6)},
        render::ConstantLight{RGB(0.05f)}};
    EXPECT_FALSE(warned(c));
}

TEST(InvertModels, ModelNamesParse) {
    for (ModelChoice m : {ModelChoice::Thread, ModelChoice::Chiang, ModelChoice::Auto})
        EXPECT_EQ(parse_model_choice(model_choice_name(m)), m);
    EXPECT_THROW(parse_model_choice("hair"), Error);
}

}  // namespace
}  // namespace loom::inverse
