#include <cmath>

#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/sim2d/cross_section.h>

namespace loom::sim2d {

TEST(CrossSection, SingleCircleIsTheThreadItself) {
    CrossSection s = single_circle(10);
    ASSERT_EQ(s.fibers.size(), 1u);
    EXPECT_EQ(s.fibers[0].r, 10);
    EXPECT_DOUBLE_EQ(s.packing_fraction(), 1);
    EXPECT_THROW(single_circle(0), Error);
}

TEST(CrossSection, RandomPackingRespectsGapAndBoundary) {
    for (double r : {0.5, 1.0, 2.0, 4.0}) {
        Rng rng(1, std::uint64_t(r * 10));
        PackingParams p{10, r, 0.05, 20000};
        CrossSection s = random_packing(p, rng);
        ASSERT_GT(s.fibers.size(), 1u) << r;
        for (std::size_t i = 0; i < s.fibers.size(); ++i) {
            const Circle& a = s.fibers[i];
            EXPECT_EQ(a.r, r);
            EXPECT_LE(std::hypot(a.x, a.y) + a.r, 10 + 1e-12);
            for (std::size_t j = i + 1; j < s.fibers.size(); ++j) {
                const Circle& b = s.fibers[j];
                EXPECT_GE(std::hypot(a.x - b.x, a.y - b.y), 2 * r + 0.05 - 1e-12);
            }
        }
        EXPECT_NO_THROW(validate(s, "test"));
        // Random sequential addition saturates well below the densest packing (~0.9).
        EXPECT_GT(s.packing_fraction(), 0.25);
        EXPECT_LT(s.packing_fraction(), 0.75);
    }
}

TEST(CrossSection, PackingIsAFunctionOfTheSeed) {
    Rng a(5, 3), b(5, 3), c(6, 3);
    PackingParams p{10, 1, 0.05, 5000};
    CrossSection sa = random_packing(p, a), sb = random_packing(p, b),
                 sc = random_packing(p, c);
    ASSERT_EQ(sa.fibers.size(), sb.fibers.size());
    for (std::size_t i = 0; i < sa.fibers.size(); ++i)
        EXPECT_EQ(sa.fibers[i].x, sb.fibers[i].x);
    EXPECT_NE(sa.fibers[0].x, sc.fibers[0].x);
}

TEST(CrossSection, MoreAttemptsFillMore) {
    Rng a(2, 0), b(2, 0);
    auto few = random_packing({10, 0.5, 0.05, 200}, a);
    auto many = random_packing({10, 0.5, 0.05, 20000}, b);
    EXPECT_LT(few.fibers.size(), many.fibers.size());
}

TEST(CrossSection, RejectsBadPackingParameters) {
    Rng rng(0, 0);
    EXPECT_THROW(random_packing({10, 11, 0.05, 10}, rng), Error);
    EXPECT_THROW(random_packing({10, -1, 0.05, 10}, rng), Error);
    EXPECT_THROW(random_packing({10, 1, -0.1, 10}, rng), Error);
    EXPECT_THROW(random_packing({10, 1, 0.05, 0}, rng), Error);
    EXPECT_THROW(random_packing({std::nan(""), 1, 0.05, 10}, rng), Error);
}

TEST(CrossSection, PackingsThatCouldHoldTooManyFibersAreRefusedBeforeAllocating) {
    // R / r = 1e6 made a grid of 1e12 cells (std::bad_alloc): the fiber count bound
    // (R / r)^2 is checked first.
    Rng rng(0, 0);
    try {
        random_packing({1e6, 1, 0.05, 10}, rng);
        ADD_FAILURE() << "no Error thrown";
    } catch (const Error& e) {
        EXPECT_EQ(e.message(),
                  "thread radius 1e+06 / fiber radius 1: up to 1e+12 fibers would fit, "
                  "more than the 1e+06 supported (R / r at most 1000)");
    }
    // At the bound a packing is made.
    EXPECT_FALSE(random_packing({1000, 1, 0.05, 10}, rng).fibers.empty());
}

TEST(CrossSection, ValidateFindsOverlapsAndStrays) {
    CrossSection overlap{10, {{0, 0, 1}, {1.5, 0, 1}}};
    try {
        validate(overlap, "f.txt");
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(e.message().find("fibers 1 and 2 overlap"), std::string::npos)
            << e.what();
        EXPECT_EQ(e.where(), "f.txt");
    }
    CrossSection stray{10, {{9.5, 0, 1}}};
    EXPECT_THROW(validate(stray, "f.txt"), Error);
    CrossSection touching{10, {{-1, 0, 1}, {1, 0, 1}}};
    EXPECT_NO_THROW(validate(touching, "f.txt"));
}

}  // namespace loom::sim2d
