#include <cmath>
#include <cstdint>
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

/// The same cylinder with a band of \p width columns whose edges are blurred by a
/// Gaussian of deviation \p sigma (a box convolved with it: erf flanks), as yarns whose
/// slopes spread uniformly draw it under a longitudinal roughness (supplement Fig. 12).
std::vector<double> blurred_box(double width, double sigma, double centre = 95) {
    std::vector<double> p(200, 0.01);
    const double s = sigma * std::sqrt(2.0);
    for (int x = 20; x < 180; ++x)
        p[std::size_t(x)] = 0.2
                            + 0.5
                                  * (std::erf((x - centre + 0.5 * width) / s)
                                     - std::erf((x - centre - 0.5 * width) / s));
    return p;
}

// A Gaussian band's full width at half maximum is 2 sqrt(2 ln 2) sigma. (Its edge is
// not the model's: a Gaussian is the limit of a narrow box blurred by it, which the fit
// trades against a wider box blurred less.)
TEST(HighlightBand, MeasuresAGaussianBandsWidthAndEdge) {
    for (const double sigma : {4.0, 10.0, 16.0}) {
        const HighlightBand b = measure_band(gaussian_band(sigma));
        EXPECT_EQ(b.first, 20);
        EXPECT_EQ(b.last, 179);
        EXPECT_NEAR(b.base, 0.2, 1e-3);
        EXPECT_NEAR(b.top, 1.2, 1e-9);
        EXPECT_DOUBLE_EQ(b.peak, 90);
        EXPECT_NEAR(b.width, 2 * std::sqrt(2 * std::log(2.0)) * sigma, 0.02 * sigma);
        EXPECT_GT(b.edge, 0.8 * 2.563 * sigma);
        EXPECT_LT(b.edge, 2.563 * sigma);
        EXPECT_NEAR(b.relative_width, b.width / 160, 1e-12);
        EXPECT_NEAR(b.relative_edge, b.edge / 160, 1e-12);
    }
}

// The claim of Fig. 12 as the measure sees it: the width follows the spread of slopes
// (the box) whatever the blur, and the edge follows the blur whatever the width: an erf
// flank rises from 10 % to 90 % over 2.563 sigma. Also with noise on the profile and the
// band on a sloping sheen.
TEST(HighlightBand, SeparatesTheBandsWidthFromItsEdge) {
    for (const double width : {40.0, 80.0})
        for (const double sigma : {2.0, 4.0, 8.0}) {
            const HighlightBand b = measure_band(blurred_box(width, sigma));
            const double edge = 2.563 * sigma;
            EXPECT_NEAR(b.width, width, 0.02 * width) << width << " " << sigma;
            EXPECT_NEAR(b.edge, edge, 0.02 * edge) << width << " " << sigma;

            // On a sheen falling across the cylinder, with 1 % noise (a fixed sequence).
            std::vector<double> p = blurred_box(width, sigma);
            std::uint32_t state = 12345;
            for (int x = 20; x < 180; ++x) {
                state = state * 1664525u + 1013904223u;
                const double noise = (double(state >> 8) / double(1u << 24) - 0.5) * 0.02;
                p[std::size_t(x)] += 0.3 * (180 - x) / 160.0 + noise;
            }
            const HighlightBand n = measure_band(p);
            EXPECT_NEAR(n.edge, edge, 0.1 * edge) << width << " " << sigma;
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
