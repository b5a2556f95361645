#include <cmath>

#include <gtest/gtest.h>

#include <loom/math/fresnel.h>

namespace loom {

TEST(Fresnel, NormalIncidence) {
    for (double eta : {1.33, 1.55, 2.4})
        EXPECT_NEAR(fresnel_dielectric(1.0, eta), sqr((eta - 1) / (eta + 1)), 1e-12);
}

TEST(Fresnel, GrazingIncidenceReflectsEverything) {
    EXPECT_NEAR(fresnel_dielectric(0.0, 1.55), 1.0, 1e-12);
}

TEST(Fresnel, TotalInternalReflectionBeyondCriticalAngle) {
    double eta = 1.55, critical = std::asin(1 / eta);
    EXPECT_EQ(fresnel_dielectric(-std::cos(critical + 0.01), eta), 1.0);
    EXPECT_LT(fresnel_dielectric(-std::cos(critical - 0.01), eta), 1.0);
}

TEST(Fresnel, SameReflectanceFromBothSides) {
    // Reciprocity: entering at theta_i and leaving at the refracted theta_t reflect
    // alike.
    double eta = 1.55;
    for (double theta_i = 0; theta_i < 1.5; theta_i += 0.1) {
        double sin_t = std::sin(theta_i) / eta;
        double cos_t = std::sqrt(1 - sin_t * sin_t);
        EXPECT_NEAR(fresnel_dielectric(std::cos(theta_i), eta),
                    fresnel_dielectric(-cos_t, eta), 1e-12);
    }
}

TEST(Fresnel, BrewsterAngleLeavesOnlyThePerpendicularPart) {
    double eta = 1.55, brewster = std::atan(eta);
    double ci = std::cos(brewster), sin_t = std::sin(brewster) / eta;
    double ct = std::sqrt(1 - sin_t * sin_t);
    double r_perp = (ci - eta * ct) / (ci + eta * ct);
    EXPECT_NEAR(fresnel_dielectric(ci, eta), r_perp * r_perp / 2, 1e-12);
}

}  // namespace loom
