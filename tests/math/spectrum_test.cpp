#include <gtest/gtest.h>

#include <loom/math/spectrum.h>

namespace loom {

using S3 = Spectrum<double, 3>;

TEST(Spectrum, ComponentWiseArithmetic) {
    S3 a(1.0, 2.0, 4.0), b(2.0);
    EXPECT_EQ(a + b, S3(3.0, 4.0, 6.0));
    EXPECT_EQ(a * b, S3(2.0, 4.0, 8.0));
    EXPECT_EQ(a / 2.0, S3(0.5, 1.0, 2.0));
    EXPECT_EQ(2.0 * a - b, S3(0.0, 2.0, 6.0));
    EXPECT_DOUBLE_EQ(a.average(), 7.0 / 3);
    EXPECT_EQ(a.max_component(), 4.0);
    EXPECT_FALSE(a.is_black());
    EXPECT_TRUE(S3(0.0).is_black());
}

TEST(Spectrum, ExpAndLuminance) {
    S3 s = exp(S3(0.0, 1.0, -1.0));
    EXPECT_DOUBLE_EQ(s[1], std::exp(1.0));
    // Rec. 709 weights sum to 1: white has luminance 1.
    EXPECT_NEAR(luminance(S3(1.0)), 1.0, 1e-12);
}

TEST(Spectrum, OneChannel) {
    Spectrum<float, 1> s(0.25f);
    EXPECT_EQ(s.average(), 0.25f);
    EXPECT_EQ((s * 4.0f)[0], 1.0f);
}

}  // namespace loom
