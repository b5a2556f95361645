// A run traced in shards and merged is the unsharded run: the integer tallies add up
// exactly, whatever the order of the parts.

#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/sim2d/simulation.h>

namespace loom::sim2d {
namespace {

Sim2dParams sweep() {
    Sim2dParams p;
    p.fibers = FiberSource::Random;
    p.fiber_radii = {1.5, 3};
    p.configs = 5;
    p.rays = 70'000;  // two ray batches per packing
    p.bins = 48;
    p.sigma_a = {0, 0.2};
    p.theta_i_deg = {0, 40};
    p.seed = 9;
    return p;
}

void expect_same(const Sim2dRun& a, const Sim2dRun& b) {
    ASSERT_EQ(a.results.size(), b.results.size());
    EXPECT_EQ(a.complete, b.complete);
    for (std::size_t i = 0; i < a.results.size(); ++i) {
        const Sim2dResult &x = a.results[i], &y = b.results[i];
        EXPECT_EQ(x.intensity, y.intensity) << i;  // bit for bit
        EXPECT_EQ(x.lobes.has_value(), y.lobes.has_value());
        if (x.lobes && y.lobes) {
            EXPECT_EQ(*x.lobes, *y.lobes);
        }
        EXPECT_EQ(x.unscattered, y.unscattered);
        EXPECT_EQ(x.absorbed, y.absorbed);
        EXPECT_EQ(x.lost, y.lost);
        EXPECT_EQ(x.mean_fibers, y.mean_fibers);
        EXPECT_EQ(x.packing_fraction, y.packing_fraction);
        EXPECT_EQ(x.rays, y.rays);
    }
}

std::vector<Sim2dTallies> shards(const Sim2dParams& p, int n) {
    std::vector<Sim2dTallies> parts;
    for (int k = 1; k <= n; ++k) parts.push_back(trace_tallies(p, {k, n}));
    return parts;
}

}  // namespace

TEST(Shards, MergedInAnyOrderAreTheUnshardedRun) {
    const Sim2dParams p = sweep();
    const Sim2dRun whole = simulate(p);
    for (const int n : {2, 3, 7}) {
        std::vector<Sim2dTallies> parts = shards(p, n);
        std::reverse(parts.begin(), parts.end());
        expect_same(normalise(p, merge_tallies(p, parts)), whole);
    }
}

// Each shard builds only the packings whose rays it traces: about 1/N of them.
TEST(Shards, EachBuildsAboutItsShareOfThePackings) {
    const Sim2dParams p = sweep();  // 5 packings x 2 batches = 10 units per setting
    const std::vector<Sim2dTallies> parts = shards(p, 5);
    for (const Sim2dTallies& part : parts) {
        ASSERT_EQ(part.sections.size(), 2u);
        const auto built = std::count_if(part.sections[0].begin(), part.sections[0].end(),
                                         [](const auto& s) { return s.has_value(); });
        EXPECT_EQ(built, 1) << part.shard.index;
        EXPECT_EQ(part.settings[0].rays, 2u * 35'000);  // its two units: one packing
    }
}

// One section (the single circle, its lobes too, and the 3D trace) shards by ray batch;
// more shards than units leave some empty, which merge like any other.
TEST(Shards, SplitOneSectionByRayBatchesAndMayBeEmpty) {
    Sim2dParams single;
    single.fibers = FiberSource::Single;
    single.rays = 200'000;  // four batches
    single.bins = 36;
    single.sigma_a = {0, 0.5};
    expect_same(normalise(single, merge_tallies(single, shards(single, 6))),
                simulate(single));

    Sim2dParams rough = sweep();
    rough.fiber_radii = {3};
    rough.configs = 2;
    rough.rays = 20'000;
    rough.theta_bins = 12;
    rough.roughness = 0.2;
    rough.theta_i_deg = {30};
    expect_same(normalise(rough, merge_tallies(rough, shards(rough, 3))),
                simulate(rough));
}

TEST(Shards, MergeRefusesMissingDuplicatedMismatchedAndUnfinishedParts) {
    const Sim2dParams p = sweep();
    std::vector<Sim2dTallies> parts = shards(p, 3);
    EXPECT_THROW(merge_tallies(p, {parts[0], parts[1]}), Error);            // missing
    EXPECT_THROW(merge_tallies(p, {parts[0], parts[1], parts[1]}), Error);  // twice
    EXPECT_THROW(merge_tallies(p, {parts[0], parts[1], trace_tallies(p, {3, 4})}),
                 Error);  // another shard count
    Sim2dParams fewer = p;
    fewer.sigma_a = {0};
    EXPECT_THROW(merge_tallies(fewer, parts), Error);  // tallies of another shape
    Sim2dTallies unfinished = parts[2];
    unfinished.complete = false;
    EXPECT_THROW(merge_tallies(p, {parts[0], parts[1], unfinished}), Error);
    EXPECT_THROW(trace_tallies(p, {4, 3}), Error);
    EXPECT_THROW(trace_tallies(p, {0, 3}), Error);
    EXPECT_THROW(Shard::parse("2of3"), Error);
    EXPECT_THROW(Shard::parse("2/"), Error);
    EXPECT_THROW(Shard::parse("-1/3"), Error);
    const Shard s = Shard::parse("2/3");
    EXPECT_EQ(s.index, 2);
    EXPECT_EQ(s.count, 3);
}

}  // namespace loom::sim2d
