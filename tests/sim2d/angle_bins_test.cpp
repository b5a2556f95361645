// The fast azimuth bins (both kernels: AVX2 where the CPU has it, and SSE2) against
// atan2's, everywhere and at the bin edges where the two could part.

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include <loom/core/rng.h>
#include <loom/sim2d/angle_bins.h>
#include <loom/sim2d/lane_tracer.h>

namespace loom::sim2d {
namespace {

using Kernel = void (*)(const float*, const float*, std::size_t, int, std::int32_t*);

/// The kernels this CPU runs, with their names.
std::vector<std::pair<const char*, Kernel>> kernels() {
    std::vector<std::pair<const char*, Kernel>> k{
        {"generic", lanes::azimuth_bins_generic}};
    if (LaneTracer::uses_avx2()) k.emplace_back("avx2", lanes::azimuth_bins_avx2);
    return k;
}

/// Every direction's bin from each kernel equals exact_azimuth_bin's.
void expect_exact(const std::vector<float>& dx, const std::vector<float>& dy, int bins) {
    for (const auto& [name, kernel] : kernels()) {
        std::vector<std::int32_t> out(dx.size(), -7);
        kernel(dx.data(), dy.data(), dx.size(), bins, out.data());
        for (std::size_t j = 0; j < dx.size(); ++j)
            ASSERT_EQ(out[j], exact_azimuth_bin(dx[j], dy[j], bins))
                << name << ", " << bins << " bins, " << dx[j] << " " << dy[j];
    }
}

}  // namespace

TEST(AngleBins, TheFastAzimuthBinsAreAtan2sForRandomDirections) {
    Rng rng(7, 0);
    for (const int bins : {2, 7, 90, 360, 3600, 1'000'000}) {
        // 200003 directions: not a multiple of 8, so the last group is partial.
        std::vector<float> dx, dy;
        for (int i = 0; i < 200'003; ++i) {
            const double phi = 2 * std::numbers::pi * rng.uniform_double();
            // Not unit: the bin depends on the direction only.
            const double scale = 0.25 + 4 * rng.uniform_double();
            dx.push_back(float(scale * std::cos(phi)));
            dy.push_back(float(scale * std::sin(phi)));
        }
        expect_exact(dx, dy, bins);
    }
}

TEST(AngleBins, TheFastAzimuthBinsAreAtan2sAtTheBinEdges) {
    for (const int bins : {2, 7, 90, 360, 3600}) {
        std::vector<float> dx, dy;
        for (int k = 0; k <= bins; ++k) {
            const double phi = -std::numbers::pi + 2 * std::numbers::pi * k / bins;
            const float x = float(std::cos(phi)), y = float(std::sin(phi));
            // The edge's direction and its neighbours a few floats away on each axis.
            for (int sx = -3; sx <= 3; ++sx)
                for (int sy = -3; sy <= 3; ++sy) {
                    float ex = x, ey = y;
                    for (int s = 0; s < std::abs(sx); ++s)
                        ex = std::nextafter(ex, sx > 0 ? 2.0f : -2.0f);
                    for (int s = 0; s < std::abs(sy); ++s)
                        ey = std::nextafter(ey, sy > 0 ? 2.0f : -2.0f);
                    dx.push_back(ex);
                    dy.push_back(ey);
                }
        }
        expect_exact(dx, dy, bins);
    }
}

TEST(AngleBins, TheAxesAndSignedZerosGetTheirBins) {
    // -x is the edge at +-pi, +0 and -0 on either side.
    expect_exact({1, -1, 0, 1, -1, 0, 0}, {0, 0, 1, -0.0f, -0.0f, -1, -0.0f}, 360);
    std::vector<float> dx{-1, -1, 1, 0}, dy{0, -0.0f, 0, 1};
    std::vector<std::int32_t> out(4);
    azimuth_bins(dx.data(), dy.data(), 2, 360, out.data());
    EXPECT_EQ(out[0], 359);  // +pi: the last bin is closed
    EXPECT_EQ(out[1], 0);
    azimuth_bins(dx.data() + 2, dy.data() + 2, 1, 360, out.data() + 2);
    azimuth_bins(dx.data() + 3, dy.data() + 3, 1, 4, out.data() + 3);
    EXPECT_EQ(out[2], 180);
    EXPECT_EQ(out[3], 3);
}

TEST(AngleBins, ThetaBinsSpanMinusToPlusNinetyDegrees) {
    EXPECT_EQ(theta_bin(-1, 90), 0);
    EXPECT_EQ(theta_bin(1, 90), 89);
    EXPECT_EQ(theta_bin(0, 90), 45);
    EXPECT_EQ(theta_bin(float(std::sin(-1e-3)), 90), 44);
    EXPECT_EQ(theta_bin(2, 90), 89);  // clamped
}

}  // namespace loom::sim2d
