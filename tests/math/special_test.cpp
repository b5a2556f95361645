#include <cmath>

#include <gtest/gtest.h>

#include <loom/math/autodiff.h>
#include <loom/math/special.h>

namespace loom {

// Reference values: libstdc++'s std::cyl_bessel_i (C++17 special functions), an
// implementation independent of ours.
TEST(BesselI0, MatchesStdlibOnTheSeriesRange) {
    for (double x = 0; x <= 12; x += 0.25)
        EXPECT_NEAR(bessel_i0(x) / std::cyl_bessel_i(0.0, x), 1.0, 2e-5) << "x = " << x;
}

TEST(BesselI0, FloatAgreesWithDouble) {
    for (float x = 0; x <= 12; x += 0.5f)
        EXPECT_NEAR(bessel_i0(x) / float(bessel_i0(double(x))), 1.0f, 1e-5f);
}

TEST(BesselI0Scaled, MatchesStdlibAndIsContinuousAt12) {
    for (double x = 0; x <= 700; x += x < 20 ? 0.5 : 17)
        EXPECT_NEAR(bessel_i0_scaled(x) / (std::cyl_bessel_i(0.0, x) * std::exp(-x)), 1,
                    5e-5)
            << "x = " << x;
    EXPECT_NEAR(bessel_i0_scaled(12.0 - 1e-9) / bessel_i0_scaled(12.0 + 1e-9), 1, 5e-5);
    EXPECT_TRUE(std::isfinite(bessel_i0_scaled(1e8)));
}

TEST(LogBesselI0, MatchesStdlibAndIsContinuousAt12) {
    for (double x = 0; x <= 700; x += x < 20 ? 0.5 : 17)
        EXPECT_NEAR(log_bessel_i0(x), std::log(std::cyl_bessel_i(0.0, x)),
                    1e-5 * std::max(1.0, x))
            << "x = " << x;
    EXPECT_NEAR(log_bessel_i0(12.0 - 1e-9), log_bessel_i0(12.0 + 1e-9), 1e-4);
    // Far beyond where I0 overflows a double, the asymptotic form stays finite.
    EXPECT_TRUE(std::isfinite(log_bessel_i0(1e6)));
}

namespace {
/// Composite Simpson integral of f on [a, b] with n (even) intervals.
template <typename F>
double simpson(const F& f, double a, double b, int n = 4000) {
    double h = (b - a) / n, sum = f(a) + f(b);
    for (int i = 1; i < n; ++i) sum += f(a + i * h) * (i % 2 ? 4 : 2);
    return sum * h / 3;
}
}  // namespace

TEST(TrimmedLogistic, IntegratesToOneAndCdfMatchesIntegral) {
    for (double s : {0.05, 0.3, 1.0, 3.0}) {
        TrimmedLogistic<double> lobe(s);
        auto pdf = [&](double x) { return lobe.pdf(x); };
        EXPECT_NEAR(simpson(pdf, -Pi, Pi), 1.0, 1e-6) << "s = " << s;
        EXPECT_NEAR(lobe.cdf(-Pi), 0.0, 1e-12);
        EXPECT_NEAR(lobe.cdf(Pi), 1.0, 1e-12);
        for (double x : {-2.0, -0.3, 0.0, 1.1, 3.0})
            EXPECT_NEAR(lobe.cdf(x), simpson(pdf, -Pi, x), 1e-6);
    }
}

TEST(TrimmedLogistic, WideScaleApproachesUniform) {
    TrimmedLogistic<double> lobe(1e4);
    EXPECT_NEAR(lobe.pdf(0.0), 1 / (2 * Pi), 1e-6);
    EXPECT_NEAR(lobe.pdf(3.0), 1 / (2 * Pi), 1e-6);
}

TEST(TrimmedLogistic, SampleInvertsTheCdf) {
    for (double s : {0.05, 0.4, 2.0}) {
        TrimmedLogistic<double> lobe(s);
        for (double u = 0.01; u < 1; u += 0.07) {
            double x = lobe.sample(u);
            EXPECT_GE(x, -Pi);
            EXPECT_LE(x, Pi);
            EXPECT_NEAR(lobe.cdf(x), u, 1e-9);
        }
    }
}

// Narrow lobes (pi / s past exp's overflow at 709): the density and its derivative in s
// stay finite; the derivative matches central differences. The inversion reaches such
// scales when an azimuthal roughness heads for its lower bound.
TEST(TrimmedLogistic, NarrowLobesHaveFiniteDerivatives) {
    for (double s : {0.004, 0.002}) {
        const TrimmedLogistic<Dual<1>> lobe(make_variable<1>(s, 0));
        const Dual<1> p = lobe.pdf(Dual<1>(0.5 * s));
        ASSERT_TRUE(std::isfinite(p.value()) && std::isfinite(p.derivatives()[0])) << s;
        const double h = 1e-4 * s;
        const double fd = (TrimmedLogistic<double>(s + h).pdf(0.5 * s)
                           - TrimmedLogistic<double>(s - h).pdf(0.5 * s))
                          / (2 * h);
        EXPECT_NEAR(p.derivatives()[0], fd, 1e-5 * std::abs(fd)) << s;
        EXPECT_NEAR(lobe.cdf(Dual<1>(0.0)).value(), 0.5, 1e-12);
    }
}

}  // namespace loom
