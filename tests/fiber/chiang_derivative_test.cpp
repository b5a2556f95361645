#include <array>

#include <gtest/gtest.h>

#include <loom/core/rng.h>
#include <loom/fiber/chiang.h>
#include <loom/math/autodiff.h>
#include <loom/math/sampling.h>

namespace loom::fiber {

// Exact forward-mode derivatives through the templated model (what fits and inversion
// use) against central finite differences of the double model.

namespace {
constexpr int k_vars = 8;  // eta, beta_m, beta_n, alpha, sigma_a (r, g, b), h
using D = Dual<k_vars>;
using Values = std::array<double, k_vars>;

template <typename T>
ChiangParams<T, 3> params_from(const std::array<T, k_vars>& x) {
    ChiangParams<T, 3> p;
    p.eta = x[0];
    p.beta_m = x[1];
    p.beta_n = x[2];
    p.alpha = x[3];
    p.sigma_a = Spectrum<T, 3>(x[4], x[5], x[6]);
    return p;
}

/// eval (3 channels) and pdf at one (wo, wi) as a function of the variables.
template <typename T>
std::array<T, 4> outputs(const std::array<T, k_vars>& x, const Vec3<double>& wo_d,
                         const Vec3<double>& wi_d) {
    ChiangBcsdf<T, 3> c(params_from(x));
    Vec3<T> wo(T(wo_d.x), T(wo_d.y), T(wo_d.z)), wi(T(wi_d.x), T(wi_d.y), T(wi_d.z));
    auto f = c.eval(x[7], wo, wi);
    return {f[0], f[1], f[2], c.pdf(x[7], wo, wi)};
}

void check_gradients(const Values& x0, const Vec3<double>& wo, const Vec3<double>& wi) {
    std::array<D, k_vars> xd;
    for (int i = 0; i < k_vars; ++i) xd[i] = make_variable<k_vars>(x0[i], i);
    std::array<D, 4> yd = outputs(xd, wo, wi);
    for (int i = 0; i < k_vars; ++i) {
        double step = 1e-6 * std::max(1.0, std::abs(x0[i]));
        Values up = x0, down = x0;
        up[i] += step;
        down[i] -= step;
        auto yu = outputs(up, wo, wi), ydn = outputs(down, wo, wi);
        for (int k = 0; k < 4; ++k) {
            double fd = (yu[k] - ydn[k]) / (2 * step);
            double ad = yd[k].derivatives()[i];
            EXPECT_NEAR(ad, fd, 1e-5 * std::max(1.0, std::abs(fd)))
                << "output " << k << " variable " << i;
        }
        // The value part is the double model's value.
        ASSERT_GT(yd[0].derivatives().norm(), 1e-6) << "no gradient at all";
        EXPECT_NEAR(yd[0].value(), outputs(x0, wo, wi)[0], 1e-12);
    }
}
}  // namespace

TEST(ChiangDerivatives, MatchFiniteDifferencesInTheLogBranch) {
    // beta_m = 0.2 gives v_0 < 0.1: the log-domain d'Eon term.
    check_gradients({1.55, 0.2, 0.35, 2.0, 0.3, 0.6, 1.2, 0.3},
                    direction_from_angles(0.4, 0.2), direction_from_angles(-0.3, 2.5));
}

TEST(ChiangDerivatives, MatchFiniteDifferencesInTheDirectBranch) {
    check_gradients({1.4, 0.6, 0.5, -3.0, 0.1, 0.2, 0.4, -0.55},
                    direction_from_angles(-0.2, -1.0), direction_from_angles(0.5, 1.7));
}

TEST(ChiangDerivatives, MatchFiniteDifferencesAtRandomConfigurations) {
    Rng rng(11, 0);
    for (int i = 0; i < 20; ++i) {
        auto u = [&] { return rng.uniform_double(); };
        Values x = {
            1.3 + 0.5 * u(), 0.15 + 0.8 * u(), 0.15 + 0.8 * u(), 6 * u() - 3, u(), u(),
            2 * u(),         1.8 * u() - 0.9};
        Vec3<double> wo = sample_uniform_sphere(Point2<double>{0.05 + 0.9 * u(), u()});
        Vec3<double> wi = sample_uniform_sphere(Point2<double>{0.05 + 0.9 * u(), u()});
        check_gradients(x, wo, wi);
    }
}

}  // namespace loom::fiber
