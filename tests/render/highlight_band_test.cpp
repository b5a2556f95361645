#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/render/highlight_band.h>

namespace loom::render {
namespace {

/// A profile of 200 columns: background 0.01 outside [20, 180), inside a diffuse level
/// 0.2 plus a Gaussian band of amplitude 1 and deviation \p sigma centred at \p centre.
std::vector<double> gaussian_band(double sigma, double centre = 90) {
    std::vector<double> p(200, 0.01);
    for (int x = 20; x < 180; ++x)
        p[std::size_t(x)] =
            0.2 + std::exp(-0.5 * (x - centre) * (x - centre) / (sigma * sigma));
    return p;
}

// A Gaussian band's full width at half maximum is 2 sqrt(2 ln 2) sigma and each flank
// rises from 10 % to 90 % over (sqrt(2 ln 10) - sqrt(2 ln 10/9)) sigma.
TEST(HighlightBand, MeasuresAGaussianBandsWidthAndEdge) {
    for (const double sigma : {4.0, 10.0, 16.0}) {
        const HighlightBand b = measure_band(gaussian_band(sigma));
        EXPECT_EQ(b.first, 20);
        EXPECT_EQ(b.last, 179);
        EXPECT_NEAR(b.base, 0.2, 1e-3);
        EXPECT_NEAR(b.top, 1.2, 1e-9);
        EXPECT_DOUBLE_EQ(b.peak, 90);
        EXPECT_NEAR(b.width, 2 * std::sqrt(2 * std::log(2.0)) * sigma, 0.02 * sigma);
        EXPECT_NEAR(
            b.rise,
            (std::sqrt(2 * std::log(10.0)) - std::sqrt(2 * std::log(10.0 / 9))) * sigma,
            0.05 * sigma);
        EXPECT_NEAR(b.relative_width, b.width / 160, 1e-12);
    }
}

// The profile of an image is the mean luminance of its rows, column by column.
TEST(HighlightBand, ProfilesTheRowsGiven) {
    Image img(30, 4);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 30; ++x) img(x, y) = RGB(float(x) * float(y));
    const std::vector<double> p = column_profile(img, 1, 3);
    ASSERT_EQ(p.size(), 30u);
    EXPECT_NEAR(p[10], 10 * 1.5, 1e-5);  // rows 1 and 2; grey's luminance is itself
    EXPECT_THROW(column_profile(img, 2, 2), Error);
    EXPECT_THROW(column_profile(img, 0, 5), Error);
}

TEST(HighlightBand, RefusesProfilesWithoutABand) {
    EXPECT_THROW(measure_band(std::vector<double>(200, 0.5)), Error);  // no cylinder
    EXPECT_THROW(measure_band(gaussian_band(10, 22)), Error);          // band at the edge
    EXPECT_THROW(measure_band(std::vector<double>(10, 0.5)), Error);
}

}  // namespace
}  // namespace loom::render
