// The single circle against its exact distribution at the supplement's ray count (10^6)
// and full 360-bin resolution, at several incidence angles (CTest label "slow").

#include <gtest/gtest.h>

#include "support/sim2d_reference.h"

namespace loom::sim2d {

TEST(Sim2dSlow, SingleCircleMatchesExactAtFullResolution) {
    Sim2dParams p;
    p.fibers = FiberSource::Single;
    p.rays = 4'000'000;
    p.bins = 360;
    p.sigma_a = {0, 0.03};
    p.theta_i_deg = {0, 25, 60};
    p.seed = 99;
    Sim2dRun run = simulate(p);
    ASSERT_EQ(run.results.size(), 6u);
    for (const Sim2dResult& r : run.results)
        test::expect_matches_exact(
            r,
            test::exact_single_circle(10, 1.55, r.sigma_a,
                                      r.theta_i_deg * test::k_pi / 180, 360),
            p.rays);
}

}  // namespace loom::sim2d
