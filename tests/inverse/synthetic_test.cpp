#include <algorithm>
#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/inverse/capture.h>
#include <loom/inverse/photo_lighting.h>
#include <loom/inverse/replay.h>
#include <loom/inverse/synthetic.h>
#include <loom/render/camera.h>

namespace loom::inverse {
namespace {

// Every view, training or held out, sees the thread lit: a good part of its pixels
// record light scattered by the thread.
TEST(Synthetic, EveryViewSeesTheLitThread) {
    for (const bool held_out : {false, true}) {
        const Capture c = synthetic_capture(24, held_out);
        EXPECT_EQ(c.photos.size(), held_out ? 2u : 6u);
        for (const Photo& p : c.photos) {
            const ReplayImage r = record_photo(c, p, {}, {.spp = 2, .vertices = 1});
            std::vector<bool> seen(r.background.size(), false);
            for (const ReplayRecord& rec : r.records) seen[rec.pixel] = true;
            const auto lit = std::count(seen.begin(), seen.end(), true);
            EXPECT_GT(double(lit), 0.2 * double(seen.size())) << p.name;
            EXPECT_LT(double(lit), 0.8 * double(seen.size())) << p.name;
        }
    }
}

// The appearance difference of two threads under common samples: 0 for the same thread;
// with every lambda 10 % larger, light scattered once is 10 % brighter, twice 21 %, k
// times 1.1^k - 1: the difference lies between 10 % and 1.1^8 - 1 (8 events at most), and
// close to the bottom, most light having scattered once.
TEST(Synthetic, AppearanceDifferenceMeasuresHowDifferentThreadsLook) {
    const Capture c = synthetic_capture(24, false);
    fiber::ThreadParams<double, 3> a;
    a.sigma_a = Spectrum<double, 3>(0.3, 0.6, 1.0);
    fiber::ThreadParams<double, 3> b = a;
    for (double& l : b.scale.lambda) l *= 1.1;
    EXPECT_EQ(appearance_difference(c, c.photos[0], a, a, 8, 1), 0.0);
    const double d = appearance_difference(c, c.photos[0], b, a, 8, 1);
    EXPECT_GT(d, 0.1);
    EXPECT_LT(d, std::pow(1.1, k_max_replay_vertices) - 1);
    EXPECT_LT(d, 0.15);
}

// The single fiber is one curve of the fiber's radius on the thread's axis (x), spanning
// it: a ply of a one-ply thread filling the thread sits on the axis.
TEST(Synthetic, SingleFiberIsOneCurveOfItsRadiusOnTheAxis) {
    const StraightThread t = single_fiber(0.05);
    const render::CurveSet set = straight_thread_curves(t);
    ASSERT_EQ(set.strand_count(), 1u);
    ASSERT_GE(set.points.size(), 4u);
    for (std::size_t i = 0; i < set.points.size(); ++i) {
        EXPECT_FLOAT_EQ(set.radii[i], 0.05f);
        EXPECT_NEAR(set.points[i].y, 0, 1e-6) << i;
        EXPECT_NEAR(set.points[i].z, 0, 1e-6) << i;
    }
    // A uniform cubic B-spline starts at (P0 + 4 P1 + P2) / 6 and ends likewise.
    const std::size_t n = set.points.size();
    EXPECT_NEAR((set.points[0].x + 4 * set.points[1].x + set.points[2].x) / 6, -1.5,
                1e-4);
    EXPECT_NEAR((set.points[n - 3].x + 4 * set.points[n - 2].x + set.points[n - 1].x) / 6,
                1.5, 1e-4);
}

// The light's angle around the thread's axis from the camera (photo_lighting.h): each
// validation view's designed angle (synthetic.h), backlit beyond 120 degrees.
TEST(Synthetic, ValidationViewsAreBacklitWhereTheLightIsBehindTheThread) {
    const ThreadAxis axis = thread_axis(straight_thread_curves(single_fiber()));
    const std::vector<Photo> views = validation_views(16);
    const std::vector<std::pair<std::string, double>> want = {
        {"front", 20.05},    {"top", 90},        {"bottom", 90},          {"side", 17.19},
        {"backlit", 159.95}, {"oblique", 68.75}, {"back-oblique", 139.89}};
    ASSERT_EQ(views.size(), want.size());
    for (std::size_t k = 0; k < views.size(); ++k) {
        EXPECT_EQ(views[k].name, want[k].first);
        EXPECT_NEAR(light_azimuth_from_camera(axis, views[k]), want[k].second, 0.01)
            << views[k].name;
        EXPECT_EQ(is_backlit(axis, views[k]), want[k].second > 120) << views[k].name;
    }
}

// Both splits train on front, top, bottom and side; the backlit view is trained on or
// held out; either way a front-lit and a backlit view are held out.
TEST(Synthetic, ValidationCaptureHoldsOutABacklitViewInBothSplits) {
    const StraightThread t = synthetic_thread();
    for (const bool train_backlit : {false, true}) {
        const ValidationCapture v = validation_capture(t, 16, train_backlit);
        std::vector<std::string> training, heldout;
        for (const Photo& p : v.training.photos) training.push_back(p.name);
        for (const Photo& p : v.heldout.photos) heldout.push_back(p.name);
        std::vector<std::string> want_training = {"front", "top", "bottom", "side"};
        std::vector<std::string> want_heldout = {"oblique", "back-oblique"};
        (train_backlit ? want_training : want_heldout)
            .insert((train_backlit ? want_training : want_heldout).end(), "backlit");
        std::sort(training.begin(), training.end());
        std::sort(heldout.begin(), heldout.end());
        std::sort(want_training.begin(), want_training.end());
        std::sort(want_heldout.begin(), want_heldout.end());
        EXPECT_EQ(training, want_training);
        EXPECT_EQ(heldout, want_heldout);
        EXPECT_EQ(v.training.thread.strand_count(), 2u);
        EXPECT_EQ(v.heldout.thread.points, v.training.thread.points);
        EXPECT_EQ(v.training.thread_radius, t.thread_radius);
        const ThreadAxis axis = thread_axis(v.training.thread);
        int backlit = 0;
        for (const Photo& p : v.training.photos) backlit += is_backlit(axis, p);
        EXPECT_EQ(backlit, train_backlit ? 1 : 0);
    }
}

TEST(Synthetic, RelativeRmsIsOverTheMaskedPixelsOfBoxFilteredImages) {
    render::Image a(2, 1), b(2, 1);
    b(0, 0) = RGB(1, 2, 2);  // |b|^2 = 9
    a(0, 0) = RGB(1, 2, 2) * 3.0f;
    b(1, 0) = RGB(1);
    a(1, 0) = RGB(5);
    EXPECT_DOUBLE_EQ(relative_rms(a, b, {true, false}), 2.0);
    EXPECT_DOUBLE_EQ(relative_rms(a, b), std::sqrt((36.0 + 48) / 12));
    EXPECT_EQ(relative_rms(b, b), 0.0);
    EXPECT_THROW(relative_rms(a, render::Image(1, 2)), Error);
    EXPECT_THROW(relative_rms(a, b, {true}), Error);
    const render::Image box = box_filtered(a, 1);
    EXPECT_EQ(box.pixels, a.pixels);
    render::Image square(2, 2);
    square.pixels = {RGB(1), RGB(2), RGB(3), RGB(6)};
    EXPECT_EQ(box_filtered(square, 2).pixels, std::vector<RGB>{RGB(3)});
    EXPECT_THROW(box_filtered(a, 2), Error);  // 1 row
}

/// The material of a Chiang fiber with absorption \p sigma_a and tilt \p alpha.
render::Material chiang(Spectrum<double, 3> sigma_a, double alpha) {
    fiber::ChiangParams<Float, 3> c;
    for (int i = 0; i < 3; ++i) c.sigma_a[i] = Float(sigma_a[i]);
    c.beta_m = 0.3f;
    c.beta_n = 0.3f;
    c.alpha = Float(alpha);
    return render::FiberMaterial{fiber::ChiangBcsdf<Float, 3>(c)};
}

/// \p image upside down.
render::Image flipped(const render::Image& image) {
    render::Image f(image.width, image.height);
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) f(x, image.height - 1 - y) = image(x, y);
    return f;
}

// A single Chiang fiber seen and lit from the front (the light beside the camera) is
// symmetric about the plane of its axis and the camera: the image matches itself upside
// down as closely as another seed's render matches it, whatever the tilt (it shifts the
// lobes along the axis, not around it); lit from above it does not. Renders are
// deterministic (the same seed: no difference), and the noise floor falls with samples
// per pixel and with box filtering.
TEST(Synthetic, SingleChiangFiberRenderIsSymmetricAndItsNoiseFloorFalls) {
    Capture c;
    const StraightThread t = single_fiber();
    c.thread = straight_thread_curves(t);
    c.thread_radius = t.thread_radius;
    c.photos = validation_views(32);
    Photo front = c.photos[0];
    front.lights.front() = render::PointLight{{0, 0, 3.5f}, RGB(16)};
    c.photos = {front, c.photos[1]};  // lit from the camera, from above
    const render::Material m = chiang({0.3, 0.5, 0.9}, 3);
    Capture a = c, b = c, same = c, coarse_a = c, coarse_b = c;
    render_photos(a, m, 64, 1);
    render_photos(b, m, 64, 11);
    render_photos(same, m, 64, 1);
    render_photos(coarse_a, m, 16, 1);
    render_photos(coarse_b, m, 16, 11);
    const std::vector<double> floor = photo_differences(a, b);
    EXPECT_EQ(photo_differences(a, same), std::vector<double>(2, 0.0));
    const std::vector<double> coarse = photo_differences(coarse_a, coarse_b),
                              blocks = photo_differences(a, b, 4);
    for (std::size_t k = 0; k < 2; ++k) {
        EXPECT_GT(floor[k], 0.0);
        EXPECT_LT(floor[k], 0.7 * coarse[k]);  // 1/2 expected: 4 times the samples
        EXPECT_LT(blocks[k], 0.5 * floor[k]);  // 1/4 expected inside the thread
    }
    const std::vector<bool> seen = thread_pixels(c, c.photos[0]);
    const auto count = std::count(seen.begin(), seen.end(), true);
    EXPECT_GT(double(count), 0.2 * double(seen.size()));
    // Under the sky alone the fiber could not outshine it (an absorbing fiber in a white
    // furnace): where it does, it shows the point light's reflection.
    double thread = 0, sky = 0;
    for (std::size_t i = 0; i < seen.size(); ++i)
        (seen[i] ? thread : sky) += a.photos[0].image.pixels[i].average();
    EXPECT_GT(thread / double(count),
              1.2 * sky / double(seen.size() - std::size_t(count)));
    const double front_mirror =
        relative_rms(a.photos[0].image, flipped(a.photos[0].image), seen);
    EXPECT_LT(front_mirror, 1.5 * floor[0] + 0.005);
    const double top_mirror = relative_rms(a.photos[1].image, flipped(a.photos[1].image),
                                           thread_pixels(c, c.photos[1]));
    EXPECT_GT(top_mirror, 3 * floor[1]);
}

// Light through the fiber is coloured by its absorption: backlit, the red-absorbing
// least fiber sends the most red, and more absorption darkens every channel.
TEST(Synthetic, BacklitChiangFiberTransmitsTheLeastAbsorbedColour) {
    const ValidationCapture v = validation_capture(single_fiber(), 32, true);
    Capture c = v.training;
    c.photos = {c.photos.back()};
    ASSERT_EQ(c.photos[0].name, "backlit");
    const std::vector<bool> seen = thread_pixels(c, c.photos[0]);
    auto thread_sum = [&](Spectrum<double, 3> sigma_a) {
        Capture r = c;
        render_photos(r, chiang(sigma_a, 2), 32, 5);
        RGB sum(0);
        for (std::size_t i = 0; i < seen.size(); ++i)
            if (seen[i]) sum += r.photos[0].image.pixels[i];
        return sum;
    };
    const RGB light = thread_sum({0.2, 0.6, 1.5}), dark = thread_sum({0.6, 1.8, 4.5});
    EXPECT_GT(light[0], 1.2 * light[1]);
    EXPECT_GT(light[1], 1.2 * light[2]);
    for (int k = 0; k < 3; ++k) EXPECT_LT(dark[k], light[k]) << k;
}

// A long thread's ply fit is a dense system of 8 control points a turn: 65,536 turns
// (`thread.end = [0, 0, 65536]`) threw std::bad_alloc, 1e6 ran for minutes.
TEST(StraightThread, MoreTurnsThanTheLimitAreRefusedBeforeTheFit) {
    StraightThread t;
    t.start = {0, 0, 0};
    t.end = {0, 0, 65536};
    t.pitch = 1;
    try {
        straight_thread_curves(t);
        ADD_FAILURE() << "no Error thrown";
    } catch (const Error& e) {
        EXPECT_EQ(e.message(),
                  "the plies make 65536 turns (axis length 65536 / pitch 1); at most 100 "
                  "are supported");
    }
    t.end = {0, 0, k_max_thread_turns};
    EXPECT_EQ(straight_thread_curves(t).strand_count(), std::size_t(t.plies));
}

}  // namespace
}  // namespace loom::inverse
