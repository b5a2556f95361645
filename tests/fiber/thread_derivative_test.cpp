#include <array>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include <loom/core/rng.h>
#include <loom/fiber/thread.h>
#include <loom/math/autodiff.h>
#include <loom/math/sampling.h>

namespace loom::fiber {

// Exact forward-mode derivatives of the thread BCSDF (what the fits of fit/ use) against
// central finite differences of the double model.

namespace {
// eta, sigma_a (r, g, b), beta_m[0..2], beta_n[0..2], lambda[0..2] (constant form),
// r0a, r0b, r0c, r1a, r2a, r2b, r2c (eq. 5 form), tilt (degrees), h.
constexpr int k_vars = 22;
constexpr int k_eta = 0, k_sigma = 1, k_beta_m = 4, k_beta_n = 7, k_lambda = 10,
              k_eq5 = 13, k_tilt = 20, k_h = 21;
using D = Dual<k_vars>;
using Values = std::array<double, k_vars>;

template <typename T>
ThreadParams<T, 3> params_from(const std::array<T, k_vars>& x, ScaleForm form) {
    ThreadParams<T, 3> p;
    p.eta = x[k_eta];
    p.sigma_a = Spectrum<T, 3>(x[k_sigma], x[k_sigma + 1], x[k_sigma + 2]);
    for (int i = 0; i < 3; ++i) {
        p.beta_m[i] = x[k_beta_m + i];
        p.beta_n[i] = x[k_beta_n + i];
        p.scale.lambda[i] = x[k_lambda + i];
    }
    p.tilt = x[k_tilt];
    p.scale.form = form;
    p.scale.r0a = x[k_eq5], p.scale.r0b = x[k_eq5 + 1], p.scale.r0c = x[k_eq5 + 2];
    p.scale.r1a = x[k_eq5 + 3];
    p.scale.r2a = x[k_eq5 + 4], p.scale.r2b = x[k_eq5 + 5], p.scale.r2c = x[k_eq5 + 6];
    return p;
}

/// eval (3 channels) and pdf at one (wo, wi) as a function of the variables.
template <typename T>
std::array<T, 4> outputs(const std::array<T, k_vars>& x, ScaleForm form,
                         const Vec3<double>& wo_d, const Vec3<double>& wi_d) {
    ThreadBcsdf<T, 3> t(params_from(x, form));
    Vec3<T> wo(T(wo_d.x), T(wo_d.y), T(wo_d.z)), wi(T(wi_d.x), T(wi_d.y), T(wi_d.z));
    auto f = t.eval(x[k_h], wo, wi);
    return {f[0], f[1], f[2], t.pdf(x[k_h], wo, wi)};
}

/// Whether variable i enters the model in this form (the scale factors of the other form
/// are ignored: their derivatives must be exactly 0).
bool used(int i, ScaleForm form) {
    if (i >= k_lambda && i < k_eq5) return form == ScaleForm::Constant;
    if (i >= k_eq5 && i < k_tilt) return form == ScaleForm::Eq5;
    return true;
}

/// For each variable, the largest |d output / d x_i| seen.
using Effect = std::array<double, k_vars>;

/// Checks every derivative of every output at one point against central differences.
void check_gradients(const Values& x0, ScaleForm form, const Vec3<double>& wo,
                     const Vec3<double>& wi, Effect& effect) {
    std::array<D, k_vars> xd;
    for (int i = 0; i < k_vars; ++i) xd[i] = make_variable<k_vars>(x0[i], i);
    const std::array<D, 4> yd = outputs(xd, form, wo, wi);
    const auto y0 = outputs(x0, form, wo, wi);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(yd[k].value(), y0[k], 1e-12 * (1 + y0[k]));
    for (int i = 0; i < k_vars; ++i) {
        const double step = 1e-6 * std::max(1.0, std::abs(x0[i]));
        Values up = x0, down = x0;
        up[i] += step;
        down[i] -= step;
        const auto yu = outputs(up, form, wo, wi), ydn = outputs(down, form, wo, wi);
        for (int k = 0; k < 4; ++k) {
            const double fd = (yu[k] - ydn[k]) / (2 * step);
            const double ad = yd[k].derivatives()[i];
            EXPECT_NEAR(ad, fd, 1e-5 * std::max(1.0, std::abs(fd)))
                << "output " << k << " variable " << i;
            effect[i] = std::max(effect[i], std::abs(ad));
        }
    }
}

/// Every variable the form uses moved some output somewhere; the scale factors of the
/// other form never did (their derivatives are exactly 0).
void expect_effects(const Effect& effect, ScaleForm form) {
    for (int i = 0; i < k_vars; ++i) {
        if (used(i, form)) {
            EXPECT_GT(effect[i], 1e-3) << "variable " << i << " has no effect";
        } else {
            EXPECT_EQ(effect[i], 0.0) << "variable " << i << " should not enter";
        }
    }
}

/// wi drawn by the double model itself with the lobe choice on a grid, so that every lobe
/// (and so every lobe's roughness and scale factor) is probed.
std::vector<Vec3<double>> directions_on_every_lobe(const Values& x, ScaleForm form,
                                                   const Vec3<double>& wo) {
    ThreadBcsdf<double, 3> t(params_from(x, form));
    std::vector<Vec3<double>> wis;
    const int n = 16;
    for (int j = 0; j < n; ++j)
        if (auto s = t.sample(x[k_h], wo, (j + 0.5) / n, {0.37, (j + 0.25) / n}))
            wis.push_back(s->wi);
    return wis;
}

/// check_gradients at directions_on_every_lobe, then expect_effects.
void check_point(const Values& x, ScaleForm form, const Vec3<double>& wo) {
    Effect effect{};
    for (const Vec3<double>& wi : directions_on_every_lobe(x, form, wo))
        check_gradients(x, form, wo, wi, effect);
    expect_effects(effect, form);
}

/// The variables with scale factors \p lambda and eq. 5 coefficients \p eq5.
Values values(double eta, std::array<double, 3> sigma, std::array<double, 3> beta_m,
              std::array<double, 3> beta_n, std::array<double, 3> lambda,
              std::array<double, 7> eq5, double tilt, double h) {
    Values x{};
    x[k_eta] = eta;
    for (int i = 0; i < 3; ++i) {
        x[k_sigma + i] = sigma[i];
        x[k_beta_m + i] = beta_m[i];
        x[k_beta_n + i] = beta_n[i];
        x[k_lambda + i] = lambda[i];
    }
    for (int i = 0; i < 7; ++i) x[k_eq5 + i] = eq5[i];
    x[k_tilt] = tilt;
    x[k_h] = h;
    return x;
}

// lambda_0 in [0.1, 0.21], lambda_1 = 0.5 cos, lambda_2 in [0.16, 0.22]: guard off.
const std::array<double, 7> k_moderate_eq5 = {-0.2, 0.3, 0.1, 0.5, 2, 5, 0.02};
// lambda_2 = 1 / (cos + 0.2) + 0.05 exceeds 1 everywhere: guard on.
const std::array<double, 7> k_large_eq5 = {0.1, 0.2, 0.15, 0.4, 1, 0.2, 0.05};
}  // namespace

// Scale factors below the energy guard: d/d lambda_p is M_tp N_tp (times T_r). The tilt's
// derivative is checked at 0 (eq. 4 itself) here and at +-2..10 degrees below.
TEST(ThreadDerivatives, MatchFiniteDifferencesWithConstantLambdas) {
    // alpha_0 = 0.2 puts the R lobe in the log-domain d'Eon branch (v < 0.1).
    check_point(values(1.55, {0.3, 0.6, 1.2}, {0.2, 0.4, 0.6}, {0.35, 0.5, 0.45},
                       {0.2, 0.5, 0.25}, k_moderate_eq5, 0, 0.3),
                ScaleForm::Constant, direction_from_angles(0.4, 0.2));
}

// Above the guard every A_tp is divided by lambda_0 + (lambda_1 + lambda_2) T_r(h = 1)
// of the least absorbing channel: its derivatives flow through that too.
TEST(ThreadDerivatives, MatchFiniteDifferencesThroughTheEnergyGuard) {
    check_point(values(1.45, {0.1, 0.5, 1.0}, {0.5, 0.3, 0.7}, {0.4, 0.6, 0.3},
                       {0.5, 0.8, 0.4}, k_moderate_eq5, 2, -0.55),
                ScaleForm::Constant, direction_from_angles(-0.2, -1.0));
}

TEST(ThreadDerivatives, MatchFiniteDifferencesWithEq5) {
    check_point(values(1.6, {0.2, 0.4, 0.8}, {0.3, 0.45, 0.6}, {0.3, 0.4, 0.5},
                       {0.2, 0.6, 0.2}, k_moderate_eq5, 4, 0.1),
                ScaleForm::Eq5, direction_from_angles(0.6, 0.0));
    check_point(values(1.5, {0.05, 0.3, 0.9}, {0.35, 0.5, 0.4}, {0.5, 0.3, 0.6},
                       {0.2, 0.6, 0.2}, k_large_eq5, -3, -0.7),
                ScaleForm::Eq5, direction_from_angles(-0.9, 0.5));
}

TEST(ThreadDerivatives, MatchFiniteDifferencesAtRandomConfigurations) {
    Rng rng(41, 0);
    Effect effect_constant{}, effect_eq5{};
    for (int i = 0; i < 24; ++i) {
        auto u = [&] { return rng.uniform_double(); };
        const ScaleForm form = i % 2 ? ScaleForm::Eq5 : ScaleForm::Constant;
        // Eq. 5 coefficients that keep every lambda positive on [0, 1] (no clamp kink);
        // half the lambda sets exceed the guard, half do not.
        const double big = i % 4 < 2 ? 1.0 : 0.3;
        const std::array<double, 7> eq5 = {
            0.2 * u() - 0.1, 0.3 * u(),     0.12 + 0.2 * u(), 0.1 + 0.8 * u(),
            2 * u() - 0.5,   1.0 + 3 * u(), 0.3 * big * u()};
        const Values x = values(
            1.3 + 0.5 * u(), {0.01 + u(), 0.01 + u(), 0.01 + 2 * u()},
            {0.15 + 0.8 * u(), 0.15 + 0.8 * u(), 0.15 + 0.8 * u()},
            {0.15 + 0.8 * u(), 0.15 + 0.8 * u(), 0.15 + 0.8 * u()},
            {0.05 + big * 0.4 * u(), 0.1 + big * 0.5 * u(), 0.05 + big * 0.4 * u()}, eq5,
            20 * u() - 10, 1.8 * u() - 0.9);
        const Vec3<double> wo =
            sample_uniform_sphere(Point2<double>{0.05 + 0.9 * u(), u()});
        ThreadBcsdf<double, 3> t(params_from(x, form));
        auto s = t.sample(x[k_h], wo, u(), {u(), u()});
        ASSERT_TRUE(s);
        check_gradients(x, form, wo, s->wi,
                        form == ScaleForm::Eq5 ? effect_eq5 : effect_constant);
        // and one direction uniform on the sphere, off the lobes' peaks
        const Vec3<double> wi = sample_uniform_sphere(Point2<double>{u(), u()});
        check_gradients(x, form, wo, wi,
                        form == ScaleForm::Eq5 ? effect_eq5 : effect_constant);
    }
    expect_effects(effect_constant, ScaleForm::Constant);
    expect_effects(effect_eq5, ScaleForm::Eq5);
}

// A ray grazing the thread's edge hits it at exactly h = +-1 (seen in path replays): the
// parameter derivatives stay finite there (asin(h) at |h| = 1 once gave 0 / 0).
TEST(ThreadDerivatives, FiniteAtTheEdgeOfTheThread) {
    ThreadParams<Dual<2>, 3> p;
    p.sigma_a = Spectrum<Dual<2>, 3>(make_variable<2>(1e-6, 0));
    p.beta_n[1] = make_variable<2>(0.5, 1);
    const ThreadBcsdf<Dual<2>, 3> t(p);
    const Vec3<Dual<2>> wo(Dual<2>(0.575858712), Dual<2>(0), Dual<2>(0.817549288)),
        wi(Dual<2>(0.60275352), Dual<2>(0.673611403), Dual<2>(0.427709937));
    for (double h : {-1.0, 1.0}) {
        const auto f = t.eval(Dual<2>(h), wo, wi);
        for (int c = 0; c < 3; ++c) {
            EXPECT_TRUE(std::isfinite(f[c].value())) << h;
            EXPECT_TRUE(std::isfinite(f[c].derivatives()[0])) << h;
            EXPECT_TRUE(std::isfinite(f[c].derivatives()[1])) << h;
        }
    }
}

}  // namespace loom::fiber
