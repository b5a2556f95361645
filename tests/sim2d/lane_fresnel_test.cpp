// The lane kernels' Fresnel decision (sim2d/lane_simd.h: fresnel_reflects with the
// cosines of the 2D refraction scaled by bravais_cosine_scale) against
// fresnel_dielectric of the 3D cosines, computed here independently in double precision:
// on the way in and on the way out, at normal and oblique incidence.

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include <loom/math/fresnel.h>
#include <loom/sim2d/lane_simd.h>

namespace loom::sim2d::lanes {
namespace {

/// Whether fresnel_reflects chooses reflection for a uniform number u (all lanes alike).
bool reflects(double u, double cos_out, double cos_in, double eta) {
    const I m = fresnel_reflects(splat(float(u)), splat(float(cos_out)),
                                 splat(float(cos_in)), float(eta));
    EXPECT_TRUE(bits(m) == 0 || bits(m) == 0xFFu);
    return bits(m) != 0;
}

TEST(LaneFresnel, DecidesAsTheReflectanceOfTheThreeDimensionalCosines) {
    int checked = 0;
    for (const double eta : {1.33, 1.55, 2.0})
        for (const double theta_deg : {0.0, 30.0, 60.0, 80.0}) {
            const double theta = theta_deg * std::numbers::pi / 180;
            const double ct = std::cos(theta), st = std::sin(theta);
            const double eta_p = std::sqrt(eta * eta - st * st) / ct;  // Bravais
            const double kappa =
                bravais_cosine_scale(float(ct), float(eta_p), float(eta));
            for (int k = 1; k <= 200; ++k) {
                const double c = k / 200.0;  // a 2D cosine to the normal
                SCOPED_TRACE(testing::Message() << eta << " " << theta_deg << " " << c);
                // Entering: the outer 3D cosine, its reflectance, the inner 2D cosine.
                const double f_in = fresnel_dielectric(ct * c, eta);
                const double inner = std::sqrt(1 - (1 - c * c) / (eta_p * eta_p));
                for (const double u : {f_in * 0.999, f_in * 1.001}) {
                    EXPECT_EQ(reflects(u, ct * c, kappa * inner, eta), u < f_in);
                    ++checked;
                }
                // Leaving from inside at 2D cosine c, where it can leave.
                const double radicand = 1 - eta_p * eta_p * (1 - c * c);
                if (radicand <= 0) continue;
                const double outer = std::sqrt(radicand);
                const double f_out = fresnel_dielectric(ct * outer, eta);
                for (const double u : {f_out * 0.999, f_out * 1.001}) {
                    EXPECT_EQ(reflects(u, ct * outer, kappa * c, eta), u < f_out);
                    ++checked;
                }
            }
        }
    EXPECT_GT(checked, 5000);  // 4800 on the way in, the rest out
}

}  // namespace
}  // namespace loom::sim2d::lanes
