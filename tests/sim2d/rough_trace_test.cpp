// The 3D trace through rough fibers (loom sim3d): its smooth limit, energy and
// determinism.

#include <cmath>
#include <numeric>

#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/core/parallel.h>
#include <loom/sim2d/simulation.h>

#include "support/sim2d_reference.h"

namespace loom::sim2d {
namespace {

using test::k_pi;

Sim2dParams rough(FiberSource fibers, double roughness, double theta_i_deg,
                  long long rays) {
    Sim2dParams p;
    p.fibers = fibers;
    p.thread_radius = 10;
    if (fibers == FiberSource::Random) {
        p.fiber_radii = {1.5};
        p.configs = 3;
    }
    p.rays = rays;
    p.bins = 90;
    p.theta_bins = 45;  // 4 degree bins: theta_o = -40 lies inside one
    p.roughness = roughness;
    p.sigma_a = {0, 0.02};
    p.theta_i_deg = {theta_i_deg};
    p.seed = 5;
    return p;
}

/// The 2D distribution: the 3D one summed over theta_o.
std::vector<double> phi_marginal(const Sim2dResult& r, int bins, int theta_bins) {
    std::vector<double> m(std::size_t(bins), 0.0);
    for (int t = 0; t < theta_bins; ++t)
        for (int b = 0; b < bins; ++b)
            m[b] += r.intensity[t * bins + b] * k_pi / theta_bins;
    return m;
}

/// Energy per incident ray in theta bin t.
double theta_energy(const Sim2dResult& r, int t, int bins, int theta_bins) {
    double e = 0;
    for (int b = 0; b < bins; ++b)
        e += r.intensity[t * bins + b] * (k_pi / theta_bins) * (2 * k_pi / bins);
    return e;
}

// Smooth fibers traced in 3D: the longitudinal direction stays on the specular cone
// theta_o = -theta_i, and the azimuthal distribution is the exact single-circle one that
// sim2d's Bravais reduction reproduces.
TEST(RoughTrace, SmoothLimitIsTheSpecularConeAndTheBravaisReduction) {
    const long long rays = 400000;
    for (double theta : {0.0, 40.0}) {
        Sim2dRun run = simulate(rough(FiberSource::Single, 0, theta, rays));
        ASSERT_EQ(run.results.size(), 2u);
        for (const Sim2dResult& r : run.results) {
            const int cone = int((-theta + 90) / 4);
            EXPECT_NEAR(theta_energy(r, cone, 90, 45), r.scattered, 1e-9) << theta;
            auto exact =
                test::exact_single_circle(10, 1.55, r.sigma_a, theta * k_pi / 180, 90);
            std::vector<double> m = phi_marginal(r, 90, 45);
            const double dphi = 2 * k_pi / 90;
            for (int k = 0; k < 90; ++k) {
                double e = exact[0][k] + exact[1][k] + exact[2][k] + exact[3][k];
                EXPECT_NEAR(m[k], e, 5 * std::sqrt(e * dphi / double(rays)) / dphi + 2e-4)
                    << "theta " << theta << " sigma_a " << r.sigma_a << " bin " << k;
            }
        }
    }
}

// A slightly rough surface stays close to the smooth limit; a rough one spreads light off
// the cone.
TEST(RoughTrace, RoughnessSpreadsLightOffTheSpecularCone) {
    const int cone = int((-40.0 + 90) / 4);
    auto off_cone = [&](double roughness) {
        Sim2dRun run = simulate(rough(FiberSource::Random, roughness, 40, 100000));
        const Sim2dResult& r = run.results[0];
        return 1 - theta_energy(r, cone, 90, 45) / r.scattered;
    };
    double nearly_smooth = off_cone(0.0002), rough_01 = off_cone(0.1),
           rough_03 = off_cone(0.3);
    EXPECT_LT(nearly_smooth, 0.005);
    EXPECT_GT(rough_01, 0.2);
    EXPECT_GT(rough_03, rough_01);
}

TEST(RoughTrace, NonAbsorbingFibersConserveEnergy) {
    for (double roughness : {0.05, 0.3, 1.0}) {
        Sim2dRun run = simulate(rough(FiberSource::Random, roughness, 30, 50000));
        const Sim2dResult& r = run.results[0];
        ASSERT_EQ(r.sigma_a, 0);
        double total = 0;
        for (int t = 0; t < 45; ++t) total += theta_energy(r, t, 90, 45);
        EXPECT_NEAR(total, r.scattered, 1e-9);
        EXPECT_NEAR(r.scattered + r.unscattered + r.lost, 1, 1e-6) << roughness;
        EXPECT_LT(r.absorbed, 1e-6);
        // Absorption only removes energy.
        EXPECT_LT(run.results[1].scattered, r.scattered);
    }
}

TEST(RoughTrace, SameBitsAtAnyThreadCount) {
    Sim2dParams p = rough(FiberSource::Random, 0.1, 20, 70000);
    set_thread_count(1);
    Sim2dRun one = simulate(p);
    set_thread_count(2);
    Sim2dRun two = simulate(p);
    set_thread_count(0);
    ASSERT_EQ(one.results.size(), two.results.size());
    for (size_t i = 0; i < one.results.size(); ++i)
        EXPECT_EQ(one.results[i].intensity, two.results[i].intensity);
}

TEST(RoughTrace, RejectsRoughnessWithoutTheThetaBins) {
    Sim2dParams p = rough(FiberSource::Single, 0.1, 0, 1000);
    p.theta_bins = 0;
    EXPECT_THROW(simulate(p), Error);
    p.theta_bins = 10;
    p.roughness = 1.5;
    EXPECT_THROW(simulate(p), Error);
    p.roughness = std::nan("");
    EXPECT_THROW(simulate(p), Error);
}

}  // namespace
}  // namespace loom::sim2d
