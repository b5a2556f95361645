#include <cmath>

#include <gtest/gtest.h>

#include <loom/sim2d/circle_grid.h>

namespace loom::sim2d {

namespace {
/// Nearest entry by brute force in double: the reference for the grid.
CircleGrid::Hit brute_force(const CrossSection& s, double ox, double oy, double dx,
                            double dy, int exclude) {
    CircleGrid::Hit best;
    double best_t = INFINITY;
    for (std::size_t i = 0; i < s.fibers.size(); ++i) {
        if (int(i) == exclude) continue;
        const Circle& c = s.fibers[i];
        double qx = c.x - ox, qy = c.y - oy, qd = qx * dx + qy * dy;
        double disc = qd * qd - (qx * qx + qy * qy - c.r * c.r);
        if (disc < 0 || qd <= 0) continue;
        double t = qd - std::sqrt(disc);
        if (t > 0 && t < best_t) best_t = t, best = {float(t), int(i)};
    }
    return best;
}
}  // namespace

TEST(CircleGrid, NearestHitMatchesBruteForce) {
    for (double r : {0.3, 0.5, 1.0, 4.0}) {
        Rng pack(3, 0);
        CrossSection s = random_packing({10, r, 0.05, 20000}, pack);
        for (double per_cell : {1.0, 6.0, 1000.0}) {
            CircleGrid grid(s, per_cell);
            Rng rng(4, 0);
            int hits = 0;
            for (int i = 0; i < 3000; ++i) {
                // Rays from random points outside all fibers, in random directions.
                double ox = 24 * rng.uniform_double() - 12,
                       oy = 24 * rng.uniform_double() - 12;
                bool inside = false;
                for (const Circle& c : s.fibers)
                    inside |= std::hypot(c.x - ox, c.y - oy) < c.r + 1e-3;
                if (inside) continue;
                double a = 2 * 3.14159265358979 * rng.uniform_double();
                double dx = std::cos(a), dy = std::sin(a);
                int exclude = int(rng.uniform_below(std::uint32_t(s.fibers.size())));
                auto expected = brute_force(s, ox, oy, dx, dy, exclude);
                auto got =
                    grid.intersect(float(ox), float(oy), float(dx), float(dy), exclude);
                ASSERT_EQ(got.fiber, expected.fiber)
                    << "r " << r << " cells/fiber " << per_cell << " ray " << i;
                if (got.fiber >= 0) {
                    EXPECT_NEAR(got.t, expected.t, 1e-4 * (1 + expected.t));
                    ++hits;
                }
            }
            EXPECT_GT(hits, 500);
        }
    }
}

TEST(CircleGrid, ResolutionFollowsTheFiberCount) {
    CircleGrid one(single_circle(10));
    EXPECT_EQ(one.resolution(), 1);
    Rng pack(3, 0);
    CircleGrid many(random_packing({10, 0.3, 0.05, 20000}, pack), 6);
    EXPECT_GT(many.resolution(), 3);
    EXPECT_GT(many.block_fill(), 1);
}

}  // namespace loom::sim2d
