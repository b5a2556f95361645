// The thread BCSDF of Xia et al. (supplement eq. 4-5): parameter checks, the scale
// factors, the attenuations, the white furnace and the energy guard, sample() against
// eval() and pdf(), and the cuticle tilt (chiang_test.cpp compares it with Chiang's).
// Reference quantities (chords, transmittances, the lobes of eq. 4) are written out here
// from the paper's definitions, independently of thread.h and lobes.h.

#include <array>
#include <cmath>
#include <utility>

#include <gtest/gtest.h>

#include <loom/core/rng.h>
#include <loom/fiber/furnace.h>
#include <loom/fiber/thread.h>
#include <loom/math/sampling.h>

namespace loom::fiber {

using Thread = ThreadBcsdf<double, 3>;
using V = Vec3<double>;
using S = Spectrum<double, 3>;
using L3 = std::array<double, 3>;

namespace {

ThreadParams<double, 3> params(L3 alpha, L3 beta, L3 lambda, S sigma_a = S(0.0),
                               double eta = 1.55) {
    ThreadParams<double, 3> p;
    p.eta = eta;
    p.sigma_a = sigma_a;
    p.beta_m = alpha;
    p.beta_n = beta;
    p.scale.form = ScaleForm::Constant;
    p.scale.lambda = lambda;
    return p;
}

/// Eq. 5 coefficients whose lambdas sum to less than 0.95 for every cos theta in [0, 1]
/// (lambda_0 <= 0.2125, lambda_1 <= 0.5, lambda_2 <= 0.22): the energy guard stays off.
ScaleFactors<double> moderate_eq5() {
    ScaleFactors<double> s;
    s.form = ScaleForm::Eq5;
    s.r0a = -0.2, s.r0b = 0.3, s.r0c = 0.1;
    s.r1a = 0.5;
    s.r2a = 2, s.r2b = 5, s.r2c = 0.02;
    return s;
}

V random_direction(Rng& rng) {
    return sample_uniform_sphere(
        Point2<double>{rng.uniform_double(), rng.uniform_double()});
}

/// The chord of the thread's circle at offset h seen at longitudinal angle theta:
/// Bravais index eta' = sqrt(eta^2 - sin^2 theta) / cos theta, sin gamma_t = h / eta',
/// sin theta_t = sin theta / eta, length 2 cos gamma_t / cos theta_t.
struct RefChord {
    double gamma_o, gamma_t, length;
};
RefChord ref_chord(double h, double sin_theta, double eta) {
    const double cos_theta = std::sqrt(1 - sin_theta * sin_theta);
    const double eta_p = std::sqrt(eta * eta - sin_theta * sin_theta) / cos_theta;
    const double sin_gamma_t = h / eta_p;
    const double sin_theta_t = sin_theta / eta;
    return {std::asin(h), std::asin(sin_gamma_t),
            2 * std::sqrt(1 - sin_gamma_t * sin_gamma_t)
                / std::sqrt(1 - sin_theta_t * sin_theta_t)};
}

/// T_r per channel.
S ref_transmittance(double h, double sin_theta, double eta, const S& sigma_a) {
    const double l = ref_chord(h, sin_theta, eta).length;
    return S(std::exp(-sigma_a[0] * l), std::exp(-sigma_a[1] * l),
             std::exp(-sigma_a[2] * l));
}

/// (1/2) int_{-1}^{1} T_r(h) dh by the midpoint rule (T_r is smooth in h since eta' > 1).
S ref_mean_transmittance(double theta_o, double eta, const S& sigma_a) {
    const int n = 20000;
    S sum(0.0);
    for (int i = 0; i < n; ++i)
        sum += ref_transmittance(-1 + 2 * (i + 0.5) / n, std::sin(theta_o), eta, sigma_a);
    return sum / double(n);
}

/// Chiang's eq. 7 and eq. 8 roughness maps.
double ref_variance(double a) {
    return std::pow(0.726 * a + 0.812 * a * a + 3.7 * std::pow(a, 20), 2);
}
double ref_logistic_scale(double b) {
    return std::sqrt(Pi / 8) * (0.265 * b + 1.194 * b * b + 5.372 * std::pow(b, 22));
}

/// d'Eon's longitudinal term (v >= 0.006 keeps every factor in double range); a tilted
/// theta_o past +-90 degrees enters with |cos theta_o| (pbrt-v4).
double ref_m(double v, double theta_i, double theta_o) {
    return std::exp(-std::sin(theta_i) * std::sin(theta_o) / v)
           * std::cyl_bessel_i(0.0, std::cos(theta_i) * std::abs(std::cos(theta_o)) / v)
           / (2 * v * std::sinh(1 / v));
}

/// Logistic of scale s trimmed to [-pi, pi], at x wrapped into [-pi, pi].
double ref_n(double s, double x) {
    x = std::remainder(x, 2 * Pi);
    auto cdf = [s](double y) { return 1 / (1 + std::exp(-y / s)); };
    const double e = std::exp(-std::abs(x) / s);
    return e / (s * (1 + e) * (1 + e)) / (cdf(Pi) - cdf(-Pi));
}

/// Eq. 4 written out: sum_p M_tp N_tp A_tp with constant lambdas (guard off), M_tp at
/// theta_o - 2 tilt (R), theta_o + tilt (TT), theta_o + 4 tilt (TRT) (Chiang et al. 2016,
/// sec. 4, as pbrt-v4 applies it).
S ref_eval(const ThreadParams<double, 3>& p, double h, const V& wo, const V& wi) {
    const double theta_o = std::asin(wo.x), theta_i = std::asin(wi.x);
    const double dphi = std::atan2(wi.z, wi.y) - std::atan2(wo.z, wo.y);
    const RefChord c = ref_chord(h, wo.x, p.eta);
    const S tr = ref_transmittance(h, wo.x, p.eta, p.sigma_a);
    S sum(0.0);
    for (int lobe = 0; lobe < 3; ++lobe) {
        const double phi = 2 * lobe * c.gamma_t - 2 * c.gamma_o + lobe * Pi;
        const double tilted = theta_o + radians(p.tilt) * std::array{-2, 1, 4}[lobe];
        const double mn = ref_m(ref_variance(p.beta_m[lobe]), theta_i, tilted)
                          * ref_n(ref_logistic_scale(p.beta_n[lobe]), dphi - phi);
        const S a = lobe == 0 ? S(1.0) : tr;
        sum += a * (p.scale.lambda[lobe] * mn);
    }
    return sum;
}

FurnaceOptions furnace(double theta_o_deg, std::uint64_t samples, FurnaceEstimator e,
                       std::uint64_t seed = 23) {
    FurnaceOptions o;
    o.theta_o_deg = theta_o_deg;
    o.samples = samples;
    o.seed = seed;
    o.estimator = e;
    return o;
}

Bcsdf thread_float(const ThreadParams<double, 3>& p) {
    return ThreadBcsdf<Float, 3>(cast_params<Float>(p));
}

const FurnaceEstimator k_estimators[] = {FurnaceEstimator::Sampled,
                                         FurnaceEstimator::Uniform};
const char* name_of(FurnaceEstimator e) {
    return e == FurnaceEstimator::Sampled ? "sampled" : "uniform";
}

}  // namespace

// (a) Every parameter is checked at construction, NaN included, with an error that names
// it.
TEST(Thread, RejectsOutOfRangeParameters) {
    using P = ThreadParams<double, 3>;
    const P good = params({0.3, 0.2, 0.5}, {0.3, 0.4, 0.6}, {0.2, 0.5, 0.2}, S(0.5));
    P good_eq5 = good;
    good_eq5.scale = moderate_eq5();
    const std::pair<const char*, void (*)(P&)> constant_cases[] = {
        {"eta", [](P& p) { p.eta = 1; }},
        {"eta", [](P& p) { p.eta = 4.5; }},
        {"eta", [](P& p) { p.eta = std::nan(""); }},
        {"sigma_a", [](P& p) { p.sigma_a = S(0.1, -1.0, 0.1); }},
        {"sigma_a", [](P& p) { p.sigma_a = S(0.1, 0.1, INFINITY); }},
        {"sigma_a", [](P& p) { p.sigma_a = S(std::nan(""), 0.1, 0.1); }},
        {"alpha_0", [](P& p) { p.beta_m[0] = 0; }},
        {"alpha_1", [](P& p) { p.beta_m[1] = 1.5; }},
        {"alpha_2", [](P& p) { p.beta_m[2] = std::nan(""); }},
        {"beta_0", [](P& p) { p.beta_n[0] = 0.005; }},
        {"beta_1", [](P& p) { p.beta_n[1] = std::nan(""); }},
        {"beta_2", [](P& p) { p.beta_n[2] = -0.3; }},
        {"lambda_0", [](P& p) { p.scale.lambda[0] = std::nan(""); }},
        {"lambda_1", [](P& p) { p.scale.lambda[1] = -0.1; }},
        {"lambda_2", [](P& p) { p.scale.lambda[2] = INFINITY; }},
        {"tilt", [](P& p) { p.tilt = 45.5; }},
        {"tilt", [](P& p) { p.tilt = std::nan(""); }},
    };
    const std::pair<const char*, void (*)(P&)> eq5_cases[] = {
        {"r0a", [](P& p) { p.scale.r0a = std::nan(""); }},
        {"r0b", [](P& p) { p.scale.r0b = INFINITY; }},
        {"r0c", [](P& p) { p.scale.r0c = -2e3; }},
        {"r1a", [](P& p) { p.scale.r1a = std::nan(""); }},
        {"r2a", [](P& p) { p.scale.r2a = -INFINITY; }},
        {"r2c", [](P& p) { p.scale.r2c = std::nan(""); }},
        {"r2b", [](P& p) { p.scale.r2b = 0; }},
        {"r2b", [](P& p) { p.scale.r2b = -1; }},
        {"r2b", [](P& p) { p.scale.r2b = std::nan(""); }},
        // r2a cos + r2b must stay positive up to cos = 1 too.
        {"r2a + r2b", [](P& p) { p.scale.r2a = -6, p.scale.r2b = 5; }},
    };
    auto rejects = [](const P& p, const char* name) {
        try {
            Thread t(p);
            ADD_FAILURE() << name << " accepted";
        } catch (const Error& e) {
            EXPECT_EQ(e.where(), "thread bcsdf");
            EXPECT_EQ(e.message().rfind(std::string(name) + " = ", 0), 0u)
                << name << ": " << e.message();
        }
    };
    for (const auto& [name, spoil] : constant_cases) {
        P bad = good;
        spoil(bad);
        rejects(bad, name);
    }
    for (const auto& [name, spoil] : eq5_cases) {
        P bad = good_eq5;
        spoil(bad);
        rejects(bad, name);
    }
    EXPECT_NO_THROW(Thread{good});
    EXPECT_NO_THROW(Thread{good_eq5});
    // The ends of the ranges are accepted, and so is a negative r2a that keeps
    // r2a cos + r2b > 0 on [0, 1].
    P edge = params({0.01, 1.0, 0.01}, {1.0, 0.01, 1.0}, {0.0, 0.0, 1e3}, S(0.0), 4.0);
    edge.tilt = -45;
    EXPECT_NO_THROW(Thread{edge});
    P negative_r2a = good_eq5;
    negative_r2a.scale.r2a = -4;
    negative_r2a.scale.r2b = 5;
    EXPECT_NO_THROW(Thread{negative_r2a});
}

// (b) The eq. 5 form is the three formulas of the supplement; the constant form ignores
// the angle; negative values clamp to 0.
TEST(Thread, ScaleFactorsFollowEq5AndClampNegatives) {
    ScaleFactors<double> s;
    s.form = ScaleForm::Eq5;
    s.r0a = -0.3, s.r0b = 0.5, s.r0c = 0.1;
    s.r1a = 0.7;
    s.r2a = 2, s.r2b = 3, s.r2c = 0.05;
    for (double c : {0.0, 0.1, 0.35, 0.5, 0.7, 0.9, 1.0}) {
        auto l = s(c);
        EXPECT_NEAR(l[0], -0.3 * c * c + 0.5 * c + 0.1, 1e-15) << c;
        EXPECT_NEAR(l[1], 0.7 * c, 1e-15) << c;
        EXPECT_NEAR(l[2], 1 / (2 * c + 3) + 0.05, 1e-15) << c;
    }

    // lambda_0 = c^2 - c + 0.2 is negative for c in (0.2764, 0.7236); lambda_1 = -0.5 c
    // is never positive; lambda_2 = 1 / (c + 2) - 0.4 is positive only below c = 0.5.
    ScaleFactors<double> neg;
    neg.form = ScaleForm::Eq5;
    neg.r0a = 1, neg.r0b = -1, neg.r0c = 0.2;
    neg.r1a = -0.5;
    neg.r2a = 1, neg.r2b = 2, neg.r2c = -0.4;
    int clamped0 = 0, clamped2 = 0;
    for (int i = 0; i <= 100; ++i) {
        const double c = i / 100.0;
        auto l = neg(c);
        const double l0 = c * c - c + 0.2, l2 = 1 / (c + 2) - 0.4;
        EXPECT_NEAR(l[0], std::max(0.0, l0), 1e-15) << c;
        EXPECT_EQ(l[1], 0.0) << c;
        EXPECT_NEAR(l[2], std::max(0.0, l2), 1e-15) << c;
        for (double x : l) EXPECT_GE(x, 0.0);
        clamped0 += l0 < 0;
        clamped2 += l2 < 0;
    }
    EXPECT_GT(clamped0, 30);  // the clamps were exercised
    EXPECT_GT(clamped2, 30);

    ScaleFactors<double> constant;  // the constant form does not depend on the angle
    constant.lambda = {0.15, 0.55, 0.25};
    for (double c : {0.0, 0.3, 1.0}) {
        auto l = constant(c);
        EXPECT_EQ(l[0], 0.15);
        EXPECT_EQ(l[1], 0.55);
        EXPECT_EQ(l[2], 0.25);
    }
}

// (c) A_t0 = lambda_0, A_t1 = lambda_1 T_r, A_t2 = lambda_2 T_r, with lambda_p at cos
// theta_o and T_r over one chord of the thread's circle.
TEST(Thread, AttenuationIsLambdaTimesChordTransmittance) {
    const S sigma_a(0.2, 0.7, 1.9);
    for (int form = 0; form < 2; ++form) {
        auto p =
            params({0.3, 0.3, 0.3}, {0.3, 0.3, 0.3}, {0.25, 0.45, 0.3}, sigma_a, 1.46);
        if (form == 1) p.scale = moderate_eq5();
        Thread t(p);
        Rng rng(31, form);
        for (int i = 0; i < 2000; ++i) {
            const double h = i == 0 ? 1.0 : i == 1 ? -1.0 : 2 * rng.uniform_double() - 1;
            const V wo =
                i == 2 ? direction_from_angles(1.55, 0.3) : random_direction(rng);
            const double cos_theta = std::sqrt(1 - wo.x * wo.x);
            const L3 lambda =
                form == 0 ? p.scale.lambda
                          : L3{-0.2 * cos_theta * cos_theta + 0.3 * cos_theta + 0.1,
                               0.5 * cos_theta, 1 / (2 * cos_theta + 5) + 0.02};
            const S tr = ref_transmittance(h, wo.x, p.eta, sigma_a);
            const auto a = t.attenuation(h, wo);
            for (int k = 0; k < 3; ++k) {
                EXPECT_NEAR(a[0][k], lambda[0], 1e-12);
                EXPECT_NEAR(a[1][k], lambda[1] * tr[k], 1e-12 * lambda[1]);
                EXPECT_NEAR(a[2][k], lambda[2] * tr[k], 1e-12 * lambda[2]);
            }
        }
    }
}

// (c, energy guard) Where lambda_0 + (lambda_1 + lambda_2) T_r(h = +-1) exceeds 1 in some
// channel, every A_tp is divided by the largest such sum: the total is at most 1 for
// every h and reaches 1 at the edge in the least absorbing channel.
TEST(Thread, EnergyGuardScalesEveryLobeByTheWorstEdgeAlbedo) {
    const S sigma_a(0.05, 0.3, 1.0);
    const L3 lambda = {0.4, 0.8, 0.4};
    Thread t(params({0.3, 0.3, 0.3}, {0.3, 0.3, 0.3}, lambda, sigma_a));
    Rng rng(32, 0);
    for (int i = 0; i < 1000; ++i) {
        const V wo = random_direction(rng);
        const double h = 2 * rng.uniform_double() - 1;
        const S edge = ref_transmittance(1.0, wo.x, 1.55, sigma_a);
        double worst = 0;
        for (int k = 0; k < 3; ++k)
            worst = std::max(worst, lambda[0] + (lambda[1] + lambda[2]) * edge[k]);
        ASSERT_GT(worst, 1);
        const double g = 1 / worst;
        const S tr = ref_transmittance(h, wo.x, 1.55, sigma_a);
        const auto a = t.attenuation(h, wo);
        for (int k = 0; k < 3; ++k) {
            EXPECT_NEAR(a[0][k], g * lambda[0], 1e-12);
            EXPECT_NEAR(a[1][k], g * lambda[1] * tr[k], 1e-12);
            EXPECT_NEAR(a[2][k], g * lambda[2] * tr[k], 1e-12);
            EXPECT_LE(a[0][k] + a[1][k] + a[2][k], 1 + 1e-12);
        }
        const auto a_edge = t.attenuation(1.0, wo);
        EXPECT_NEAR(a_edge[0][0] + a_edge[1][0] + a_edge[2][0], 1, 1e-12);
    }
}

// Eq. 4 itself: S_t = sum_p M_tp(alpha_p) N_tp(beta_p) A_tp, against the d'Eon term,
// trimmed logistic and deflections written out here (std::cyl_bessel_i for I0).
TEST(Thread, EvalIsTheSumOfScaledSingleFiberLobes) {
    // The first set has only direct-domain d'Eon terms; the second puts alpha_0, alpha_1
    // in the log domain (v < 0.1) with I0 past its series range; each at tilt 0, 2, -4.
    const ThreadParams<double, 3> sets[] = {
        params({0.35, 0.5, 0.8}, {0.2, 0.45, 0.7}, {0.3, 0.45, 0.2}, S(0.1, 0.4, 1.2),
               1.6),
        params({0.15, 0.25, 0.6}, {0.6, 0.15, 0.3}, {0.1, 0.3, 0.5}, S(0.5), 1.33),
    };
    Rng rng(33, 0);
    for (int i = 0; i < 6000; ++i) {
        ThreadParams<double, 3> p = sets[i % 2];
        p.tilt = std::array{0.0, 2.0, -4.0}[i % 3];
        Thread t(p);
        const V wo = sample_uniform_sphere(
            Point2<double>{0.02 + 0.96 * rng.uniform_double(), rng.uniform_double()});
        const V wi = random_direction(rng);
        const double h = 2 * rng.uniform_double() - 1;
        const S expected = ref_eval(p, h, wo, wi);
        const S f = t.eval(h, wo, wi);
        for (int k = 0; k < 3; ++k)
            ASSERT_NEAR(f[k], expected[k], 1e-4 * expected[k] + 1e-12)
                << "wo " << wo.x << " " << wo.y << " " << wo.z << " h " << h << " tilt "
                << p.tilt;
    }
}

TEST(Thread, EvalAndPdfAreFiniteAndNonNegativeEverywhere) {
    Rng rng(34, 0);
    for (double beta : {0.01, 0.1, 0.5, 1.0}) {
        auto p = params({beta, beta, beta}, {beta, 1.0, beta}, {0.2, 0.5, 0.3},
                        S(0.0, 0.5, 3.0));
        for (int form = 0; form < 2; ++form) {
            if (form == 1) p.scale = moderate_eq5();
            Thread t(p);
            for (int i = 0; i < 2000; ++i) {
                const double h =
                    i % 10 == 0 ? (i % 20 ? 1.0 : -1.0) : 2 * rng.uniform_double() - 1;
                const V wo = i % 7 == 0 ? V(1, 0, 0) : random_direction(rng);
                const V wi = random_direction(rng);
                const S f = t.eval(h, wo, wi);
                const double pdf = t.pdf(h, wo, wi);
                for (int k = 0; k < 3; ++k)
                    ASSERT_TRUE(std::isfinite(f[k]) && f[k] >= 0) << "beta " << beta;
                ASSERT_TRUE(std::isfinite(pdf) && pdf >= 0) << "beta " << beta;
            }
        }
    }
}

// For a fixed (h, wo), int S_t d wi = sum_p A_tp and int pdf d wi = 1: each M_tp N_tp is
// a density on the sphere. Midpoint rule in (sin theta_i, phi_i).
TEST(Thread, EvalIntegratesToTheAttenuationSumAtEachOffset) {
    const auto p =
        params({0.3, 0.45, 0.6}, {0.35, 0.5, 0.8}, {0.25, 0.5, 0.2}, S(0.2, 0.5, 1.0));
    Thread t(p);
    const int nu = 400, nv = 800;
    for (auto [h, theta_o] : {std::pair(0.3, 0.4), std::pair(-0.85, -0.9)}) {
        const V wo = direction_from_angles(theta_o, 0.6);
        S sum(0.0);
        double pdf_sum = 0;
        for (int i = 0; i < nu; ++i)
            for (int j = 0; j < nv; ++j) {
                const double s = -1 + 2 * (i + 0.5) / nu;
                const double phi = -Pi + 2 * Pi * (j + 0.5) / nv;
                const V wi = direction_from_angles(std::asin(s), phi);
                sum += t.eval(h, wo, wi);
                pdf_sum += t.pdf(h, wo, wi);
            }
        const double cell = (2.0 / nu) * (2 * Pi / nv);
        const auto a = t.attenuation(h, wo);
        const S total = a[0] + a[1] + a[2];
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(sum[k] * cell, total[k], 2e-3 * total[k]);
        EXPECT_NEAR(pdf_sum * cell, 1, 2e-3);
    }
}

// (d) White furnace: sigma_a = 0 and constant lambdas summing to s <= 1 give albedo s,
// for both estimators, several theta_o and roughnesses.
TEST(Thread, WhiteFurnaceGivesTheLambdaSum) {
    struct Case {
        L3 alpha, beta, lambda;
    };
    const Case cases[] = {
        {{0.2, 0.2, 0.2}, {0.25, 0.25, 0.25}, {0.2, 0.6, 0.2}},  // narrow, s = 1
        {{0.5, 0.4, 0.6}, {0.5, 0.7, 0.4}, {0.1, 0.5, 0.25}},    // mixed, s = 0.85
        {{0.9, 0.8, 1.0}, {0.9, 1.0, 0.8}, {0.3, 0.15, 0.1}},    // wide, s = 0.55
    };
    for (const Case& k : cases) {
        const double s = k.lambda[0] + k.lambda[1] + k.lambda[2];
        Bcsdf m = thread_float(params(k.alpha, k.beta, k.lambda));
        for (double theta_o : {0.0, 35.0, -65.0})
            for (FurnaceEstimator e : k_estimators) {
                FurnaceResult r = directional_albedo(m, furnace(theta_o, 1 << 19, e));
                for (int c = 0; c < 3; ++c)
                    EXPECT_NEAR(r.albedo[c], s,
                                std::max(4 * double(r.std_error[c]), 1e-4))
                        << name_of(e) << " theta_o " << theta_o << " s " << s;
                if (e == FurnaceEstimator::Sampled) {  // every weight is exactly s
                    EXPECT_LT(r.std_error[0], 1e-5);
                }
            }
    }
}

// (d) With absorption the albedo is lambda_0 + (lambda_1 + lambda_2) E_h[T_r(h)], E_h by
// quadrature here.
TEST(Thread, AbsorbingAlbedoMatchesTheTransmittanceIntegral) {
    const S sigma_a(0.15, 0.5, 1.4);
    const L3 lambda = {0.2, 0.55, 0.25};
    const double eta = 1.5;
    Bcsdf m =
        thread_float(params({0.4, 0.3, 0.5}, {0.4, 0.6, 0.5}, lambda, sigma_a, eta));
    for (double theta_o : {0.0, 50.0}) {
        const S tr = ref_mean_transmittance(radians(theta_o), eta, sigma_a);
        const S exact = S(lambda[0]) + tr * (lambda[1] + lambda[2]);
        for (FurnaceEstimator e : k_estimators) {
            FurnaceResult r = directional_albedo(m, furnace(theta_o, 1 << 20, e, 24));
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(r.albedo[c], exact[c], 4 * double(r.std_error[c]) + 1e-4)
                    << name_of(e) << " theta_o " << theta_o << " channel " << c;
        }
        EXPECT_LT(exact[2], exact[1]);
        EXPECT_LT(exact[1], exact[0]);
        EXPECT_GT(exact[2], lambda[0]);
    }
}

// (e) The energy guard: lambdas summing to 1.6 without absorption give albedo 1; with
// absorption, the guarded value g (lambda_0 + (lambda_1 + lambda_2) E_h[T_r]).
TEST(Thread, EnergyGuardCapsTheAlbedoAtOne) {
    const L3 lambda = {0.4, 0.8, 0.4};
    for (FurnaceEstimator e : k_estimators) {
        Bcsdf m = thread_float(params({0.3, 0.4, 0.5}, {0.4, 0.5, 0.6}, lambda));
        for (double theta_o : {0.0, 45.0}) {
            FurnaceResult r = directional_albedo(m, furnace(theta_o, 1 << 19, e, 25));
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(r.albedo[c], 1, std::max(4 * double(r.std_error[c]), 1e-4))
                    << name_of(e) << " theta_o " << theta_o;
        }
    }
    const S sigma_a(0.1, 0.4, 1.0);
    const double theta_o = radians(20.0);
    Bcsdf m = thread_float(params({0.3, 0.4, 0.5}, {0.4, 0.5, 0.6}, lambda, sigma_a));
    const S edge = ref_transmittance(1.0, std::sin(theta_o), 1.55, sigma_a);
    const double g = 1 / (lambda[0] + (lambda[1] + lambda[2]) * edge[0]);
    const S exact =
        (S(lambda[0])
         + ref_mean_transmittance(theta_o, 1.55, sigma_a) * (lambda[1] + lambda[2]))
        * g;
    for (FurnaceEstimator e : k_estimators) {
        FurnaceResult r = directional_albedo(m, furnace(20, 1 << 19, e, 26));
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(r.albedo[c], exact[c], 4 * double(r.std_error[c]) + 1e-4)
                << name_of(e) << " channel " << c;
            EXPECT_LT(r.albedo[c], 1);
        }
    }
}

// (e) Eq. 5 with lambda_2 = 1 / (cos theta + 0.01) blows up towards grazing angles
// (lambda_2 ~ 36 at 89 degrees): the albedo never exceeds 1 beyond noise.
TEST(Thread, EnergyGuardHoldsForEq5NearGrazingAngles) {
    for (double sigma : {0.0, 0.3}) {
        ThreadParams<double, 3> p =
            params({0.4, 0.4, 0.5}, {0.4, 0.5, 0.6}, {0.2, 0.6, 0.2}, S(sigma));
        p.scale.form = ScaleForm::Eq5;
        p.scale.r0a = 0, p.scale.r0b = 0.1, p.scale.r0c = 0.2;
        p.scale.r1a = 0.6;
        p.scale.r2a = 1, p.scale.r2b = 0.01, p.scale.r2c = 0;
        Bcsdf m = thread_float(p);
        for (double theta_o : {0.0, 60.0, 80.0, 85.0, 88.0, 89.0}) {
            const auto l = p.scale(std::cos(radians(theta_o)));
            ASSERT_GT(l[0] + l[1] + l[2], 1.1) << theta_o;  // unguarded, eq. 5 overshoots
            for (FurnaceEstimator e : k_estimators) {
                FurnaceResult r = directional_albedo(m, furnace(theta_o, 1 << 18, e, 27));
                for (int c = 0; c < 3; ++c) {
                    EXPECT_LE(r.albedo[c], 1 + std::max(4 * double(r.std_error[c]), 1e-4))
                        << name_of(e) << " sigma_a " << sigma << " theta_o " << theta_o;
                    // Without absorption the guard leaves exactly 1.
                    if (sigma == 0) {
                        EXPECT_NEAR(r.albedo[c], 1,
                                    std::max(4 * double(r.std_error[c]), 1e-4))
                            << name_of(e) << " theta_o " << theta_o;
                    }
                }
            }
        }
    }
}

// (f) sample() is consistent with eval() and pdf(), and its weight value / pdf is
// sum_p A_tp: per channel for grey absorption, as a channel average in general.
TEST(Thread, SampleWeightsEqualTheAttenuationSum) {
    Rng rng(35, 0);
    int samples = 0;
    for (int config = 0; config < 40; ++config) {
        auto u = [&] { return rng.uniform_double(); };
        const bool grey = config % 2 == 0;
        const double s0 = 2 * u();
        const S sigma_a = grey ? S(s0) : S(s0, 2 * u(), 4 * u());
        auto p = params({0.05 + 0.95 * u(), 0.05 + 0.95 * u(), 0.05 + 0.95 * u()},
                        {0.05 + 0.95 * u(), 0.05 + 0.95 * u(), 0.05 + 0.95 * u()},
                        {u(), u(), u()}, sigma_a, 1.2 + 0.6 * u());
        if (config % 4 == 3) {
            p.scale = moderate_eq5();
            p.scale.r2b = 0.05 + u();  // guard on at some angles
        }
        p.tilt = config % 3 == 0 ? 0.0 : 20 * u() - 10;
        Thread t(p);
        for (int i = 0; i < 500; ++i) {
            const V wo = random_direction(rng);
            const double h = 2 * u() - 1;
            auto s = t.sample(h, wo, u(), {u(), u()});
            ASSERT_TRUE(s);
            ASSERT_GT(s->pdf, 0);
            ASSERT_GE(s->lobe, 0);
            ASSERT_LT(s->lobe, 3);
            ASSERT_NEAR(length(s->wi), 1, 1e-12);
            ++samples;

            const S f = t.eval(h, wo, s->wi);
            const double pdf = t.pdf(h, wo, s->wi);
            for (int k = 0; k < 3; ++k) ASSERT_NEAR(s->value[k], f[k], 1e-7 * f[k]);
            ASSERT_NEAR(s->pdf, pdf, 1e-7 * pdf);

            const auto a = t.attenuation(h, wo);
            const S total = a[0] + a[1] + a[2];
            ASSERT_NEAR(s->value.average() / s->pdf, total.average(),
                        1e-12 * total.average());
            if (grey) {
                for (int k = 0; k < 3; ++k)
                    ASSERT_NEAR(s->value[k] / s->pdf, total[k], 1e-12 * total[k]);
            }
        }
    }
    EXPECT_EQ(samples, 20000);
}

// Lobe p is chosen with probability A_tp / sum_q A_tq (channel averages).
TEST(Thread, LobeSelectionFrequenciesFollowTheAttenuations) {
    auto p = params({0.3, 0.3, 0.3}, {0.3, 0.3, 0.3}, {0.1, 0.6, 0.3}, S(0.2, 0.6, 1.5));
    Thread t(p);
    const V wo = direction_from_angles(0.5, -0.3);
    const double h = 0.4;
    const auto a = t.attenuation(h, wo);
    const double total = a[0].average() + a[1].average() + a[2].average();
    Rng rng(36, 0);
    const int n = 200000;
    std::array<int, 3> count{};
    for (int i = 0; i < n; ++i) {
        auto s = t.sample(h, wo, rng.uniform_double(),
                          {rng.uniform_double(), rng.uniform_double()});
        ASSERT_TRUE(s);
        ++count[s->lobe];
    }
    for (int q = 0; q < 3; ++q) {
        const double prob = a[q].average() / total;
        EXPECT_NEAR(double(count[q]) / n, prob, 4 * std::sqrt(prob * (1 - prob) / n))
            << "lobe " << q;
    }
}

// No lobe carries energy: sample() gives nothing, eval() and pdf() are 0.
TEST(Thread, ZeroLambdasScatterNothing) {
    Thread t(params({0.3, 0.3, 0.3}, {0.3, 0.3, 0.3}, {0.0, 0.0, 0.0}));
    const V wo = direction_from_angles(0.2, 0.1), wi = direction_from_angles(-0.2, 2.0);
    EXPECT_FALSE(t.sample(0.1, wo, 0.5, {0.5, 0.5}));
    EXPECT_EQ(t.eval(0.1, wo, wi), S(0.0));
    EXPECT_EQ(t.pdf(0.1, wo, wi), 0.0);
}

TEST(Thread, FloatAgreesWithDouble) {
    auto pd =
        params({0.25, 0.35, 0.5}, {0.3, 0.45, 0.6}, {0.2, 0.5, 0.3}, S(0.2, 0.5, 1.0));
    Thread td(pd);
    auto mf = std::get<ThreadBcsdf<Float, 3>>(thread_float(pd));
    Rng rng(37, 0);
    for (int i = 0; i < 500; ++i) {
        const V wo = random_direction(rng), wi = random_direction(rng);
        const double h = 2 * rng.uniform_double() - 1;
        const S fd = td.eval(h, wo, wi);
        const auto ff =
            mf.eval(Float(h), Vec3<Float>(Float(wo.x), Float(wo.y), Float(wo.z)),
                    Vec3<Float>(Float(wi.x), Float(wi.y), Float(wi.z)));
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(ff[k], fd[k], 1e-3 * std::max(1.0, fd[k]));
    }
}

TEST(Thread, OneChannelMatchesEachChannelOfRgb) {
    const auto p3 =
        params({0.3, 0.4, 0.5}, {0.3, 0.5, 0.7}, {0.2, 0.5, 0.3}, S(0.1, 0.5, 2.0));
    ThreadParams<double, 1> p1;
    p1.sigma_a = Spectrum<double, 1>(0.5);
    p1.beta_m = p3.beta_m;
    p1.beta_n = p3.beta_n;
    p1.scale = p3.scale;
    ThreadBcsdf<double, 1> t1(p1);
    Thread t3(p3);
    Rng rng(38, 0);
    for (int i = 0; i < 200; ++i) {
        const V wo = random_direction(rng), wi = random_direction(rng);
        const double h = 2 * rng.uniform_double() - 1;
        EXPECT_NEAR(t1.eval(h, wo, wi)[0], t3.eval(h, wo, wi)[1], 1e-12);
    }
}

// (g) Tilt 0 is eq. 4 bit for bit: eval and pdf equal the untilted lobes of lobes.h, and
// sample() draws theta_i about theta_o itself.
TEST(Thread, TiltZeroIsTheUntiltedModelExactly) {
    const auto p =
        params({0.2, 0.45, 0.7}, {0.3, 0.5, 0.25}, {0.3, 0.5, 0.2}, S(0.2, 0.5, 1.0));
    Thread t(p);
    Rng rng(39, 0);
    for (int i = 0; i < 1000; ++i) {
        const V wo = random_direction(rng), wi = random_direction(rng);
        const double h = 2 * rng.uniform_double() - 1;
        const OutgoingDirection<double> o(wo);
        const Chord<double> c = single_chord(h, o.sin_theta, o.cos_theta, p.eta);
        const double sin_i = wi.x, cos_i = safe_sqrt(1 - sqr(sin_i));
        const auto a = t.attenuation(h, wo);
        const auto pick = lobe_selection(a);
        L3 mn;
        for (int q = 0; q < 3; ++q)
            mn[q] = LongitudinalLobe<double>(longitudinal_variance(p.beta_m[q]))
                        .eval(cos_i, o.cos_theta, sin_i, o.sin_theta)
                    * azimuthal_scattering(
                        o.relative_azimuth(wi), q,
                        TrimmedLogistic<double>(azimuthal_scale(p.beta_n[q])), c.gamma_o,
                        c.gamma_t);
        EXPECT_EQ(t.eval(h, wo, wi), a[0] * mn[0] + a[1] * mn[1] + a[2] * mn[2]);
        EXPECT_EQ(t.pdf(h, wo, wi), pick[0] * mn[0] + pick[1] * mn[1] + pick[2] * mn[2]);
        const Point2<double> u{rng.uniform_double(), rng.uniform_double()};
        const auto s = t.sample(h, wo, rng.uniform_double(), u);
        ASSERT_TRUE(s);
        EXPECT_EQ(s->wi.x,
                  LongitudinalLobe<double>(longitudinal_variance(p.beta_m[s->lobe]))
                      .sample_sin_theta_i(u.x, u.y, o.sin_theta, o.cos_theta));
    }
}

// (g) Located numerically, each narrow lobe's longitudinal peak moves in theta_i by
// +2 tilt (R), -tilt (TT), -4 tilt (TRT): the mirror of theta_o - 2 tilt, theta_o + tilt,
// theta_o + 4 tilt.
TEST(Thread, TiltMovesEachLobesLongitudinalPeak) {
    const V wo = direction_from_angles(radians(20.0), 0.0);
    auto peak_deg = [&](int lobe, double tilt) {
        L3 lambda{double(lobe == 0), double(lobe == 1), double(lobe == 2)};
        ThreadParams<double, 3> p = params({0.05, 0.05, 0.05}, {0.3, 0.3, 0.3}, lambda);
        p.tilt = tilt;
        Thread t(p);
        double best = -1, best_deg = 0;
        for (double deg = -37; deg < -3; deg += 0.002) {
            const double f =
                t.eval(0, wo, direction_from_angles(radians(deg), lobe * Pi))[0];
            if (f > best) best = f, best_deg = deg;
        }
        return best_deg;
    };
    for (double tilt : {2.0, 4.0, -3.0})
        for (int lobe = 0; lobe < 3; ++lobe)
            EXPECT_NEAR(peak_deg(lobe, tilt) - peak_deg(lobe, 0),
                        (std::array{2, -1, -4}[lobe] * tilt), 0.03)
                << "lobe " << lobe << " tilt " << tilt;
}

}  // namespace loom::fiber
