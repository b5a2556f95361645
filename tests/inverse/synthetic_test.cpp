#include <cmath>

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace loom::inverse
