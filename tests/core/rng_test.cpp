#include <cmath>
#include <set>
#include <vector>

#include <gtest/gtest.h>
#include <pcg_random.hpp>

#include <loom/core/rng.h>

namespace loom {

TEST(Rng, SameSeedAndUnitGiveSameSequence) {
    Rng a(42, 7), b(42, 7);
    for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.next_u32(), b.next_u32());
}

TEST(Rng, IsPcg32OfTheHashedSeedAndUnit) {
    // The reference implementation, seeded as Rng documents it.
    for (const std::uint64_t seed : {0ull, 1ull, 42ull, 0xfedcba9876543210ull})
        for (const std::uint64_t unit : {0ull, 5ull, 1ull << 40}) {
            pcg32 reference(
                Rng::splitmix64(seed),
                Rng::splitmix64(unit ^ Rng::splitmix64(seed + 0x632be59bd9b4e019u)));
            Rng rng(seed, unit);
            for (int i = 0; i < 10'000; ++i) {
                if (i % 2 == 0) {
                    ASSERT_EQ(rng.next_u32(), reference())
                        << seed << " " << unit << " " << i;
                } else {
                    const std::uint32_t n = 3 + std::uint32_t(i) * 2654435761u % 1000;
                    ASSERT_EQ(rng.uniform_below(n), reference(n)) << n;
                }
            }
        }
}

TEST(Rng, FillGivesTheNumbersOfNextU32InOrder) {
    for (std::size_t n = 0; n <= 13; ++n) {
        Rng one(7, n), many(7, n);
        std::vector<std::uint32_t> filled(n, 0);
        many.fill(filled);
        for (std::size_t j = 0; j < n; ++j)
            ASSERT_EQ(filled[j], one.next_u32()) << n << " " << j;
        // And the stream goes on from there.
        for (int i = 0; i < 5; ++i) ASSERT_EQ(many.next_u32(), one.next_u32()) << n;
    }
    Rng one(8, 0), many(8, 0);
    std::vector<std::uint32_t> filled(4096);
    many.fill(filled);
    for (const std::uint32_t x : filled) ASSERT_EQ(x, one.next_u32());
    EXPECT_EQ(Rng::to_double(filled[0], filled[1]), Rng(8, 0).uniform_double());
}

TEST(Rng, UnitsAndSeedsGiveDistinctStreams) {
    std::set<std::uint32_t> firsts;
    for (std::uint64_t unit = 0; unit < 64; ++unit)
        firsts.insert(Rng(1, unit).next_u32());
    for (std::uint64_t seed = 2; seed < 66; ++seed)
        firsts.insert(Rng(seed, 0).next_u32());
    // 128 draws of 32 bits: a collision would be a one-in-a-million accident.
    EXPECT_EQ(firsts.size(), 128u);
}

TEST(Rng, NeighbouringStreamsAreUncorrelated) {
    Rng a(3, 10), b(3, 11);
    const int n = 100000;
    double sab = 0, sa = 0, sb = 0, saa = 0, sbb = 0;
    for (int i = 0; i < n; ++i) {
        double x = a.uniform_double(), y = b.uniform_double();
        sa += x, sb += y, sab += x * y, saa += x * x, sbb += y * y;
    }
    double cov = sab / n - sa / n * sb / n;
    double corr =
        cov / std::sqrt((saa / n - sa * sa / n / n) * (sbb / n - sb * sb / n / n));
    EXPECT_LT(std::abs(corr), 5 / std::sqrt(double(n)));
}

TEST(Rng, UniformsAreInUnitIntervalWithRightMoments) {
    Rng rng(9, 0);
    const int n = 200000;
    double sum_f = 0, sum_d = 0, sum_d2 = 0;
    for (int i = 0; i < n; ++i) {
        float f = rng.uniform_float();
        double d = rng.uniform_double();
        ASSERT_GE(f, 0.0f);
        ASSERT_LT(f, 1.0f);
        ASSERT_GE(d, 0.0);
        ASSERT_LT(d, 1.0);
        sum_f += f, sum_d += d, sum_d2 += d * d;
    }
    // Mean 1/2 (std of the mean 0.29/sqrt(n)), second moment 1/3.
    EXPECT_NEAR(sum_f / n, 0.5, 5 * 0.29 / std::sqrt(double(n)));
    EXPECT_NEAR(sum_d / n, 0.5, 5 * 0.29 / std::sqrt(double(n)));
    EXPECT_NEAR(sum_d2 / n, 1.0 / 3, 5 * 0.3 / std::sqrt(double(n)));
}

TEST(Rng, UniformBelowCoversRangeEvenly) {
    Rng rng(5, 1);
    int counts[7] = {};
    const int n = 70000;
    for (int i = 0; i < n; ++i) {
        std::uint32_t k = rng.uniform_below(7);
        ASSERT_LT(k, 7u);
        ++counts[k];
    }
    for (int c : counts) EXPECT_NEAR(c, n / 7, 5 * std::sqrt(n / 7.0));
}

}  // namespace loom
