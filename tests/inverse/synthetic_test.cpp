#include <cmath>

#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/inverse/capture.h>
#include <loom/inverse/replay.h>
#include <loom/inverse/synthetic.h>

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
