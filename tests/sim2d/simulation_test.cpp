#include <cmath>

#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/core/parallel.h>
#include <loom/sim2d/simulation.h>
#include <loom/sim2d/tracer.h>

#include "support/sim2d_reference.h"

namespace loom::sim2d {

using test::exact_single_circle;
using test::expect_matches_exact;
using test::k_pi;

namespace {

Sim2dParams single(double sigma_a, double theta_i_deg, long long rays, int bins) {
    Sim2dParams p;
    p.fibers = FiberSource::Single;
    p.thread_radius = 10;
    p.rays = rays;
    p.bins = bins;
    p.sigma_a = {sigma_a};
    p.theta_i_deg = {theta_i_deg};
    p.seed = 11;
    return p;
}

Sim2dParams random(std::vector<double> radii, int configs, long long rays) {
    Sim2dParams p;
    p.fibers = FiberSource::Random;
    p.fiber_radii = std::move(radii);
    p.configs = configs;
    p.rays = rays;
    p.bins = 72;
    p.seed = 3;
    return p;
}

/// Fraction of scattered energy leaving backwards (|phi_s| > 90 degrees).
double backscatter(const Sim2dResult& r) {
    double back = 0, total = 0;
    const int bins = int(r.intensity.size());
    for (int k = 0; k < bins; ++k) {
        double phi = -k_pi + (k + 0.5) * 2 * k_pi / bins;
        total += r.intensity[k];
        if (std::abs(phi) > k_pi / 2) back += r.intensity[k];
    }
    return back / total;
}

}  // namespace

TEST(Sim2d, SingleCircleMatchesTheExactLobeIntegral) {
    const long long rays = 400000;
    Sim2dRun run = simulate(single(0.02, 0, rays, 90));
    ASSERT_EQ(run.results.size(), 1u);
    expect_matches_exact(run.results[0], exact_single_circle(10, 1.55, 0.02, 0, 90),
                         rays);
}

// Oblique incidence: Bravais index in the plane, real eta in Fresnel, 3D path lengths.
TEST(Sim2d, ObliqueSingleCircleMatchesTheExactLobeIntegral) {
    const long long rays = 400000;
    const double theta = 40;
    Sim2dRun run = simulate(single(0.02, theta, rays, 90));
    expect_matches_exact(run.results[0],
                         exact_single_circle(10, 1.55, 0.02, theta * k_pi / 180, 90),
                         rays);
}

TEST(Sim2d, NormalIncidenceIsThePlain2DTrace) {
    Optics o(1.55, 0);
    EXPECT_EQ(o.eta_p, 1.55f);
    EXPECT_EQ(o.cos_theta, 1.0f);
    EXPECT_EQ(o.inv_cos_theta_t, 1.0f);
    Optics oblique(1.55, 0.6);
    EXPECT_GT(oblique.eta_p, 1.55f);  // the Bravais index grows with theta
}

TEST(Sim2d, AllAbsorptionLevelsComeFromOneTrace) {
    Sim2dParams p = single(0, 0, 100000, 72);
    p.sigma_a = {0, 0.05};
    Sim2dRun both = simulate(p);
    p.sigma_a = {0.05};
    Sim2dRun alone = simulate(p);
    // Same paths (the reflect/refract choices ignore sigma_a): identical tallies.
    EXPECT_EQ(both.results[1].intensity, alone.results[0].intensity);
}

TEST(Sim2d, EnergyIsConservedWithoutAbsorption) {
    Sim2dRun run = simulate(random({0.5, 2.0}, 4, 50000));
    for (const Sim2dResult& r : run.results) {
        double scattered = 0;
        for (double v : r.intensity) scattered += v * 2 * k_pi / 72;
        EXPECT_NEAR(scattered + r.unscattered + r.lost, 1, 1e-6);
        EXPECT_LT(r.absorbed, 1e-6);
        EXPECT_LT(r.lost, 1e-4);      // the interaction cap almost never bites
        EXPECT_GT(r.unscattered, 0);  // gaps between fibers let some light through
        EXPECT_GT(r.mean_fibers, 1);
    }
}

TEST(Sim2d, BackscatterGrowsAsFibersShrinkAndManyFibersApproachOne) {
    Sim2dRun single_run = simulate(single(0, 0, 200000, 72));
    Sim2dRun multi = simulate(random({1.0, 2.0, 4.0, 9.9}, 8, 100000));
    double b_single = backscatter(single_run.results[0]);
    double b1 = backscatter(multi.results[0]), b2 = backscatter(multi.results[1]);
    double b4 = backscatter(multi.results[2]), b99 = backscatter(multi.results[3]);
    EXPECT_GT(b1, b2);
    EXPECT_GT(b2, b4);
    EXPECT_GT(b4, b_single);  // multiple fibers scatter more light back (supplement 1.2)
    // r -> R: one fiber filling the thread is the single circle.
    EXPECT_NEAR(b99, b_single, 0.01);
    double l1 = 0, total = 0;
    for (std::size_t k = 0; k < 72; ++k) {
        l1 +=
            std::abs(multi.results[3].intensity[k] - single_run.results[0].intensity[k]);
        total += single_run.results[0].intensity[k];
    }
    EXPECT_LT(l1 / total, 0.1);
}

TEST(Sim2d, SameSeedSameResultAtAnyThreadCount) {
    Sim2dParams p = random({0.7}, 3, 70000);
    p.sigma_a = {0, 0.1};
    p.theta_i_deg = {0, 30};
    set_thread_count(1);
    Sim2dRun one = simulate(p);
    set_thread_count(2);
    Sim2dRun two = simulate(p);
    set_thread_count(0);
    ASSERT_EQ(one.results.size(), two.results.size());
    for (std::size_t i = 0; i < one.results.size(); ++i) {
        EXPECT_EQ(one.results[i].intensity, two.results[i].intensity);  // bitwise
        EXPECT_EQ(one.results[i].absorbed, two.results[i].absorbed);
    }
    p.seed += 1;
    EXPECT_NE(simulate(p).results[0].intensity, one.results[0].intensity);
}

TEST(Sim2d, UnscatteredRaysCanBeIncluded) {
    Sim2dParams p = random({1.0}, 2, 20000);
    Sim2dRun without = simulate(p);
    p.include_unscattered = true;
    Sim2dRun with = simulate(p);
    const std::size_t forward = 36;  // the bin holding phi = 0
    EXPECT_NEAR(
        with.results[0].intensity[forward] - without.results[0].intensity[forward],
        with.results[0].unscattered / (2 * k_pi / 72), 1e-9);
}

TEST(Sim2d, AStopRequestReturnsWhatFinished) {
    std::atomic<bool> stop{true};
    Sim2dRun run = simulate(random({1.0}, 2, 1000), &stop);
    EXPECT_FALSE(run.complete);
    EXPECT_TRUE(run.results.empty());
}

TEST(Sim2d, RejectsBadParameters) {
    auto rejects = [](Sim2dParams p) { EXPECT_THROW(simulate(p), Error); };
    Sim2dParams p = random({10.0}, 1, 10);  // r = R
    rejects(p);
    p = random({1.0}, 1, 0);  // no rays
    rejects(p);
    p = random({1.0}, 1, 10);
    p.sigma_a = {-1};
    rejects(p);
    p = random({1.0}, 1, 10);
    p.theta_i_deg = {90};
    rejects(p);
    p = random({1.0}, 1, 10);
    p.bins = 1;
    rejects(p);
    p = random({1.0}, 0, 10);
    rejects(p);
}

TEST(Sim2d, TooManyPossibleFibersAreRefusedUpFront) {
    // `loom sim2d --fibers random --thread-radius 1e6 --fiber-radius 1` (std::bad_alloc):
    // validate bounds the fiber count before any packing is made.
    Sim2dParams p = random({1.0}, 1, 10);
    p.thread_radius = 1e6;
    try {
        p.validate();
        ADD_FAILURE() << "no Error thrown";
    } catch (const Error& e) {
        EXPECT_NE(e.message().find("more than the 1e+06 supported"), std::string::npos)
            << e.message();
        EXPECT_EQ(e.where(), "sim2d");
    }
}

}  // namespace loom::sim2d
