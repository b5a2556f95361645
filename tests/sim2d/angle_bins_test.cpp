// The fast azimuth bin against atan2's, everywhere and at the bin edges where the two
// could part.

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include <loom/core/rng.h>
#include <loom/sim2d/angle_bins.h>

namespace loom::sim2d {

TEST(AngleBins, TheFastAzimuthBinIsAtan2sForRandomDirections) {
    Rng rng(7, 0);
    for (const int bins : {2, 7, 90, 360, 3600}) {
        for (int i = 0; i < 200'000; ++i) {
            const double phi = 2 * std::numbers::pi * rng.uniform_double();
            const float dx = float(std::cos(phi)), dy = float(std::sin(phi));
            ASSERT_EQ(azimuth_bin(dx, dy, bins), exact_azimuth_bin(dx, dy, bins))
                << bins << " bins, " << dx << " " << dy;
        }
    }
}

TEST(AngleBins, TheFastAzimuthBinIsAtan2sAtTheBinEdges) {
    for (const int bins : {2, 7, 90, 360}) {
        for (int k = 0; k <= bins; ++k) {
            const double phi = -std::numbers::pi + 2 * std::numbers::pi * k / bins;
            const float x = float(std::cos(phi)), y = float(std::sin(phi));
            // The edge's direction and its neighbours a few floats away on each axis.
            for (int sx = -3; sx <= 3; ++sx)
                for (int sy = -3; sy <= 3; ++sy) {
                    float dx = x, dy = y;
                    for (int s = 0; s < std::abs(sx); ++s)
                        dx = std::nextafter(dx, sx > 0 ? 2.0f : -2.0f);
                    for (int s = 0; s < std::abs(sy); ++s)
                        dy = std::nextafter(dy, sy > 0 ? 2.0f : -2.0f);
                    ASSERT_EQ(azimuth_bin(dx, dy, bins), exact_azimuth_bin(dx, dy, bins))
                        << bins << " bins, edge " << k << ": " << dx << " " << dy;
                }
        }
    }
    // The axes and signed zeros: -x is the edge at +-pi, +0 and -0 on either side.
    for (const float dy : {0.0f, -0.0f})
        for (const float dx : {1.0f, -1.0f, 0.0f})
            if (dx != 0 || dy != 0) {
                EXPECT_EQ(azimuth_bin(dx, dy, 360), exact_azimuth_bin(dx, dy, 360));
            }
    EXPECT_EQ(azimuth_bin(-1, 0, 360), 359);  // +pi: the last bin is closed
    EXPECT_EQ(azimuth_bin(-1, -0.0f, 360), 0);
    EXPECT_EQ(azimuth_bin(1, 0, 360), 180);
    EXPECT_EQ(azimuth_bin(0, 1, 4), 3);
}

TEST(AngleBins, ThetaBinsSpanMinusToPlusNinetyDegrees) {
    EXPECT_EQ(theta_bin(-1, 90), 0);
    EXPECT_EQ(theta_bin(1, 90), 89);
    EXPECT_EQ(theta_bin(0, 90), 45);
    EXPECT_EQ(theta_bin(float(std::sin(-1e-3)), 90), 44);
    EXPECT_EQ(theta_bin(2, 90), 89);  // clamped
}

}  // namespace loom::sim2d
