#include <cmath>

#include <gtest/gtest.h>

#include <loom/core/rng.h>
#include <loom/fiber/chiang.h>
#include <loom/fiber/thread.h>
#include <loom/math/sampling.h>

namespace loom::fiber {

using Chiang = ChiangBcsdf<double, 3>;
using V = Vec3<double>;
using S = Spectrum<double, 3>;

namespace {
ChiangParams<double, 3> params(double beta_m, double beta_n, double sigma_a = 0,
                               double alpha = 0) {
    ChiangParams<double, 3> p;
    p.beta_m = beta_m;
    p.beta_n = beta_n;
    p.sigma_a = S(sigma_a);
    p.alpha = alpha;
    return p;
}
V random_direction(Rng& rng) {
    return sample_uniform_sphere(
        Point2<double>{rng.uniform_double(), rng.uniform_double()});
}
const double k_betas[] = {0.1, 0.3, 0.5, 0.7, 0.9};
}  // namespace

TEST(Chiang, RejectsOutOfRangeParameters) {
    auto rejects = [](ChiangParams<double, 3> p, const char* name) {
        try {
            Chiang c(p);
            ADD_FAILURE() << name << " accepted";
        } catch (const Error& e) {
            EXPECT_EQ(e.where(), "chiang fiber");
            EXPECT_EQ(e.message().rfind(name, 0), 0u) << e.message();
        }
    };
    using P = ChiangParams<double, 3>;
    const std::pair<const char*, void (*)(P&)> cases[] = {
        {"beta_m", [](P& p) { p.beta_m = 0; }},
        {"beta_n", [](P& p) { p.beta_n = 1.5; }},
        {"eta", [](P& p) { p.eta = std::nan(""); }},
        {"eta", [](P& p) { p.eta = 1; }},
        {"alpha", [](P& p) { p.alpha = 60; }},
        {"sigma_a", [](P& p) { p.sigma_a = S(0.1, -1.0, 0.1); }},
        {"sigma_a", [](P& p) { p.sigma_a = S(INFINITY); }},
    };
    const P p = params(0.3, 0.3);
    for (const auto& [name, spoil] : cases) {
        P bad = p;
        spoil(bad);
        rejects(bad, name);
    }
    EXPECT_NO_THROW(Chiang{p});
}

TEST(Chiang, AttenuationConservesEnergyWithoutAbsorption) {
    Chiang c(params(0.3, 0.3));
    Rng rng(1, 0);
    for (int i = 0; i < 1000; ++i) {
        double h = 2 * rng.uniform_double() - 1;
        auto ap = c.attenuation(h, random_direction(rng));
        S sum = ap[0] + ap[1] + ap[2] + ap[3];
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(sum[k], 1, 1e-9);
    }
}

TEST(Chiang, EvalIsFiniteAndNonNegativeEverywhere) {
    Rng rng(2, 0);
    for (double beta : {0.01, 0.1, 0.5, 1.0}) {
        Chiang c(params(beta, beta, 0.5, 3));
        for (int i = 0; i < 2000; ++i) {
            double h = i % 10 == 0 ? (i % 20 ? 1.0 : -1.0) : 2 * rng.uniform_double() - 1;
            V wo =
                i % 7 == 0 ? V(1, 0, 0) : random_direction(rng);  // along the fiber too
            V wi = random_direction(rng);
            S f = c.eval(h, wo, wi);
            double pdf = c.pdf(h, wo, wi);
            for (int k = 0; k < 3; ++k) {
                ASSERT_TRUE(std::isfinite(f[k]) && f[k] >= 0) << "beta " << beta;
            }
            ASSERT_TRUE(std::isfinite(pdf) && pdf >= 0);
        }
    }
}

// pbrt-v4's HOnTheEdge: h = -1 with low roughness must not produce NaN.
TEST(Chiang, HOnTheEdge) {
    Chiang c(params(0.1, 0.1, 0.0));
    V wo(0.54986966, 0.03359017, 0.83457476), wi(-0.37383357, -0.91920084, 0.12376696);
    S f = c.eval(-1, wo, wi);
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(std::isfinite(f[k]));
    auto s = c.sample(-1, wo, 0.3, Point2<double>{0.6, 0.2});
    ASSERT_TRUE(s);
    EXPECT_TRUE(std::isfinite(s->pdf));
}

TEST(Chiang, FloatAgreesWithDouble) {
    ChiangParams<float, 3> pf;
    pf.sigma_a = Spectrum<float, 3>(0.2f, 0.5f, 1.0f);
    pf.beta_m = 0.25f;
    pf.beta_n = 0.4f;
    ChiangParams<double, 3> pd;
    pd.sigma_a = S(0.2, 0.5, 1.0);
    pd.beta_m = 0.25;
    pd.beta_n = 0.4;
    ChiangBcsdf<float, 3> cf(pf);
    Chiang cd(pd);
    Rng rng(3, 0);
    for (int i = 0; i < 500; ++i) {
        V wo = random_direction(rng), wi = random_direction(rng);
        double h = 2 * rng.uniform_double() - 1;
        S fd = cd.eval(h, wo, wi);
        auto ff = cf.eval(float(h), Vec3<float>(float(wo.x), float(wo.y), float(wo.z)),
                          Vec3<float>(float(wi.x), float(wi.y), float(wi.z)));
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(ff[k], fd[k], 1e-3 * std::max(1.0, fd[k]));
    }
}

TEST(Chiang, OneChannelMatchesEachChannelOfRgb) {
    ChiangParams<double, 1> p1;
    p1.sigma_a = Spectrum<double, 1>(0.5);
    ChiangParams<double, 3> p3;
    p3.sigma_a = S(0.1, 0.5, 2.0);
    ChiangBcsdf<double, 1> c1(p1);
    Chiang c3(p3);
    Rng rng(4, 0);
    for (int i = 0; i < 100; ++i) {
        V wo = random_direction(rng), wi = random_direction(rng);
        double h = 2 * rng.uniform_double() - 1;
        EXPECT_NEAR(c1.eval(h, wo, wi)[0], c3.eval(h, wo, wi)[1], 1e-12);
    }
}

// The d'Eon term of each lobe integrates to one against cos(theta_i) d theta_i, in both
// the direct and the log-domain branch.
TEST(Chiang, LongitudinalTermIsNormalised) {
    for (double beta_m : {0.05, 0.2, 0.5, 1.0})
        for (double theta_o : {-1.2, -0.3, 0.0, 0.8}) {
            LongitudinalLobe<double> lobe(longitudinal_variance(beta_m));
            int n = 20000;
            double sum = 0;
            for (int i = 0; i < n; ++i) {
                double theta_i = -Pi / 2 + Pi * (i + 0.5) / n;
                sum += lobe.eval(std::cos(theta_i), std::cos(theta_o), std::sin(theta_i),
                                 std::sin(theta_o))
                       * std::cos(theta_i) * Pi / n;
            }
            EXPECT_NEAR(sum, 1, 2e-3) << "beta_m " << beta_m << " theta_o " << theta_o;
        }
}

// pbrt's WhiteFurnace: a random wo, h uniform, wi uniform on the sphere; sigma_a = 0.
TEST(Chiang, WhiteFurnaceUniform) {
    Rng rng(5, 0);
    V wo = random_direction(rng);
    for (double beta_m : k_betas)
        for (double beta_n : k_betas) {
            Chiang c(params(beta_m, beta_n));
            const int n = beta_m < 0.5 || beta_n < 0.5 ? 300000 : 60000;
            double sum = 0;
            for (int i = 0; i < n; ++i) {
                double h = -1 + 2 * rng.uniform_double();
                V wi = random_direction(rng);
                sum += c.eval(h, wo, wi).average();
            }
            double avg = sum / (n * uniform_sphere_pdf<double>());
            EXPECT_GE(avg, 0.95) << beta_m << " " << beta_n;
            EXPECT_LE(avg, 1.05) << beta_m << " " << beta_n;
        }
}

// pbrt's WhiteFurnaceSampled and SamplingWeights: with sigma_a = 0 every sample weight
// is 1.
TEST(Chiang, SampleWeightsAreOneWithoutAbsorption) {
    Rng rng(6, 0);
    for (double beta_m : k_betas)
        for (double beta_n : k_betas) {
            Chiang c(params(beta_m, beta_n));
            double sum = 0;
            const int n = 10000;
            for (int i = 0; i < n; ++i) {
                V wo = random_direction(rng);
                double h = -1 + 2 * rng.uniform_double();
                auto s = c.sample(h, wo, rng.uniform_double(),
                                  {rng.uniform_double(), rng.uniform_double()});
                ASSERT_TRUE(s && s->pdf > 0);
                double w = s->value.average() / s->pdf;
                ASSERT_GT(w, 0.999) << beta_m << " " << beta_n;
                ASSERT_LT(w, 1.001) << beta_m << " " << beta_n;
                sum += w;
            }
            EXPECT_GE(sum / n, 0.99);
            EXPECT_LE(sum / n, 1.01);
        }
}

// pbrt's SamplingConsistency: importance-sampled and uniform estimates of a smooth
// illumination Li(w) = w.z^2 agree within 5 % with absorption.
TEST(Chiang, SamplingConsistency) {
    Rng rng(7, 0);
    for (double beta_m : {0.2, 0.4, 0.6, 0.8})
        for (double beta_n : {0.4, 0.6, 0.8}) {
            Chiang c(params(beta_m, beta_n, 0.25));
            const int n = 65536;
            double importance = 0, uniform = 0;
            for (int i = 0; i < n; ++i) {
                V wo = random_direction(rng);
                double h = -1 + 2 * rng.uniform_double();
                auto s = c.sample(h, wo, rng.uniform_double(),
                                  {rng.uniform_double(), rng.uniform_double()});
                if (s && s->pdf > 0)
                    importance += s->value.average() * sqr(s->wi.z) / s->pdf;
                V wi = random_direction(rng);
                uniform += c.eval(h, wo, wi).average() * sqr(wi.z)
                           / uniform_sphere_pdf<double>();
            }
            EXPECT_NEAR(importance / uniform, 1, 0.05) << beta_m << " " << beta_n;
        }
}

TEST(Chiang, ColourAndMelaninGiveTheExpectedAbsorption) {
    // Darker colour -> more absorption; white -> none.
    S white = sigma_a_from_color(S(1.0), 0.3);
    EXPECT_EQ(white, S(0.0));
    S brown = sigma_a_from_color(S(0.5, 0.3, 0.1), 0.3);
    EXPECT_LT(brown[0], brown[1]);
    EXPECT_LT(brown[1], brown[2]);
    EXPECT_THROW(sigma_a_from_color(S(0.0, 0.5, 0.5), 0.3), Error);
    S m = sigma_a_from_melanin(1.3, 0.2);
    EXPECT_NEAR(m[0], 1.3 * 0.419 + 0.2 * 0.187, 1e-12);
    EXPECT_THROW(sigma_a_from_melanin(-1.0, 0.0), Error);
}

// Perf-notes: the R highlight of a fiber lit from one side sits on that side. A fiber
// along x, viewer on +z, light above at +y: the half-vector points up, so the specular
// (R) response must be strongest at the upper edge, where the surface normal turns
// towards the light.
TEST(Chiang, HighlightLandsOnTheLitSide) {
    Chiang c(params(0.2, 0.3, 5.0));  // absorbing: R dominates
    const V tangent(1, 0, 0), wo(0, 0, 1), wi = normalize(V(0, 1, 1));
    double best_h_offset = 0, best = -1;
    for (double y = -0.99; y <= 0.99; y += 0.01) {
        // Hit point on the cylinder seen from +z at height y: normal (0, y, sqrt(1-y^2)).
        V n(0, y, std::sqrt(1 - y * y));
        FiberFrame<double> f(tangent, n);
        double value =
            c.eval(offset_h(f.to_local(wo)), f.to_local(wo), f.to_local(wi))[0];
        if (value > best) best = value, best_h_offset = y;
    }
    EXPECT_GT(best_h_offset, 0.2);  // the mirror normal is at y = sin(22.5 deg) = 0.38
    EXPECT_LT(best_h_offset, 0.6);
}

// The thread BCSDF's tilt (thread.h) moves its R lobe exactly as Chiang's: with only R
// carrying energy (lambda = (1, 0, 0); Chiang's transmitted lobes absorbed away), the
// thread is Chiang's fiber divided by its Fresnel factor, at every tilt.
TEST(Chiang, TheThreadsTiltedRLobeIsChiangs) {
    Rng rng(40, 0);
    for (double tilt : {0.0, 2.0, 4.0, -3.0, 10.0}) {
        ThreadParams<double, 3> p;
        p.beta_m[0] = 0.25, p.beta_n[0] = 0.4, p.scale.lambda = {1, 0, 0};
        p.tilt = tilt;
        ChiangParams<double, 3> c;
        c.beta_m = 0.25, c.beta_n = 0.4, c.alpha = tilt, c.sigma_a = S(1e5);
        ThreadBcsdf<double, 3> t(p);
        ChiangBcsdf<double, 3> chiang(c);
        for (int i = 0; i < 300; ++i) {
            const V wo = random_direction(rng), wi = random_direction(rng);
            const double h = 2 * rng.uniform_double() - 1;
            const double f = chiang.attenuation(h, wo)[0][0];
            ASSERT_EQ(chiang.attenuation(h, wo)[1], S(0.0));
            const double mn = chiang.eval(h, wo, wi)[0] / f;  // Chiang's M_0 N_0
            EXPECT_NEAR(t.eval(h, wo, wi)[0], mn, 1e-12 * mn) << tilt;
            EXPECT_NEAR(t.pdf(h, wo, wi), chiang.pdf(h, wo, wi), 1e-12 * mn) << tilt;
        }
    }
}

}  // namespace loom::fiber
