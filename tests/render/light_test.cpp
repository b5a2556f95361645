#include <Eigen/Geometry>
#include <cmath>

#include <gtest/gtest.h>

#include <loom/core/rng.h>
#include <loom/render/light.h>

namespace loom::render {
namespace {

Image test_map() {
    Image img(16, 8);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 16; ++x) img(x, y) = Spectrum<float, 3>(0.1f * float(x % 5));
    img(3, 2) = Spectrum<float, 3>(50, 40, 30);  // a sun
    return img;
}

// The integral of the map's radiance over the sphere, pixel by pixel: each pixel covers
// dphi = 2 pi / W and theta in [pi y / H, pi (y + 1) / H].
double sphere_integral(const Image& img) {
    double sum = 0;
    for (int y = 0; y < img.height; ++y) {
        const double t0 = Pi * y / img.height, t1 = Pi * (y + 1) / img.height;
        const double solid = 2 * Pi / img.width * (std::cos(t0) - std::cos(t1));
        for (int x = 0; x < img.width; ++x) sum += luminance(img(x, y)) * solid;
    }
    return sum;
}

TEST(EnvMap, SamplingDensityMatchesPdfAndIntegratesTheMap) {
    const Image img = test_map();
    Eigen::Matrix3d rot =
        Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, 1, 0.2).normalized())
            .toRotationMatrix();
    EnvMapLight light(img, rot, 2.0f);
    Rng rng(1, 2);
    double estimate = 0;
    int agree = 0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
        float pdf = 0;
        const Vec3f d = light.sample({rng.uniform_float(), rng.uniform_float()}, &pdf);
        ASSERT_GT(pdf, 0);
        // pdf() finds the same pixel except within rounding of a pixel edge.
        agree += std::abs(light.pdf(d) - pdf) < 1e-3f * pdf;
        EXPECT_NEAR(length(d), 1, 1e-5);
        estimate += luminance(light.radiance(d)) / pdf / n;
    }
    EXPECT_GT(agree, n - n / 1000);
    // Importance sampling by luminance: radiance / pdf is nearly constant, so the
    // estimate is sharp.
    EXPECT_NEAR(estimate, 2 * sphere_integral(img), 2e-3 * 2 * sphere_integral(img));
}

TEST(EnvMap, MitsubaMappingPutsTheTopRowUpAndTheCentreAlongMinusZ) {
    Image img(4, 2);
    img(0, 0) = Spectrum<float, 3>(1, 0, 0);  // top row, first column
    img(2, 1) = Spectrum<float, 3>(0, 1, 0);  // bottom row, u in [0.5, 0.75)
    EnvMapLight light(img, Eigen::Matrix3d::Identity(), 1.0f);
    // Up (+y) is v = 0; u = atan2(x, -z) / 2 pi: -z is u = 0, +x is u = 0.25.
    EXPECT_EQ(light.radiance(normalize(Vec3f(0.1f, 1, -0.1f)))[0], 1);
    // Down and towards +z (u = 0.5 + a little, v > 0.5).
    EXPECT_EQ(light.radiance(normalize(Vec3f(-0.1f, -1, 0.5f)))[1], 1);
}

}  // namespace
}  // namespace loom::render
