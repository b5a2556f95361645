#include <array>
#include <variant>

#include <gtest/gtest.h>

#include <loom/core/parallel.h>
#include <loom/fiber/furnace.h>

namespace loom::fiber {

namespace {
Bcsdf chiang(Float beta_m, Float beta_n, RGB sigma_a) {
    ChiangParams<Float, 3> p;
    p.beta_m = beta_m;
    p.beta_n = beta_n;
    p.sigma_a = sigma_a;
    return ChiangBcsdf<Float, 3>(p);
}

FurnaceOptions options(double theta_o, std::uint64_t samples, FurnaceEstimator e) {
    FurnaceOptions o;
    o.theta_o_deg = theta_o;
    o.samples = samples;
    o.seed = 17;
    o.estimator = e;
    return o;
}

/// The thread BCSDF with lobe energies \p lambda and cuticle tilt \p tilt (degrees).
Bcsdf thread(std::array<Float, 3> lambda, RGB sigma_a, Float tilt) {
    ThreadParams<Float, 3> p;
    p.beta_m = {0.3f, 0.4f, 0.5f};
    p.beta_n = {0.4f, 0.6f, 0.5f};
    p.scale.lambda = lambda;
    p.sigma_a = sigma_a;
    p.tilt = tilt;
    return ThreadBcsdf<Float, 3>(p);
}

/// (1/2) int A_p(h) dh summed over lobes, by the midpoint rule: each lobe's M_p N_p
/// integrates to one over the sphere, so this is the exact directional albedo (summed in
/// double: 20000 floats would lose 1e-4).
Spectrum<double, 3> albedo_from_attenuation(const Bcsdf& model, double theta_o) {
    Vec3f wo = direction_from_angles(Float(theta_o * Pi / 180), Float(0));
    const int n = 20000;
    Spectrum<double, 3> sum(0.0);
    for (int i = 0; i < n; ++i) {
        Float h = Float(-1 + 2 * (i + 0.5) / n);
        std::visit(
            [&](const auto& m) {
                for (const RGB& a : m.attenuation(h, wo))
                    for (int c = 0; c < 3; ++c) sum[c] += double(a[c]);
            },
            model);
    }
    return sum / double(n);
}
}  // namespace

TEST(Furnace, WhiteFurnaceIsOneForBothEstimators) {
    Bcsdf m = chiang(0.3f, 0.3f, RGB(0));
    for (auto e : {FurnaceEstimator::Sampled, FurnaceEstimator::Uniform}) {
        FurnaceResult r = directional_albedo(m, options(30, 1 << 20, e));
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(r.albedo[c], 1, std::max(4 * r.std_error[c], 1e-4f));
    }
}

// With absorption the weights are no longer 1: both estimators must still agree with the
// exact albedo, E_h[sum_p A_p], within their standard errors.
TEST(Furnace, AbsorbingAlbedoMatchesTheAttenuationIntegral) {
    Bcsdf m = chiang(0.4f, 0.5f, RGB(0.2f, 0.6f, 1.5f));
    for (double theta_o : {0.0, 40.0}) {
        const Spectrum<double, 3> exact = albedo_from_attenuation(m, theta_o);
        for (auto e : {FurnaceEstimator::Sampled, FurnaceEstimator::Uniform}) {
            FurnaceResult r = directional_albedo(m, options(theta_o, 1 << 20, e));
            for (int c = 0; c < 3; ++c)
                EXPECT_NEAR(r.albedo[c], exact[c], 4 * r.std_error[c] + 1e-4)
                    << "theta_o " << theta_o << " channel " << c;
        }
        EXPECT_LT(exact[2], exact[1]);  // more absorption, less albedo
        EXPECT_LT(exact[1], exact[0]);
    }
}

// The cuticle tilt rotates each lobe's M_p, which stays a density (M on |cos theta_o'|):
// at 2 and 4 degrees the thread's albedo is still its attenuation integral (lambda sum
// 0.9 without absorption), and the energy guard still caps lambdas summing to 1.6 at 1.
TEST(Furnace, TiltedThreadAlbedoMatchesTheAttenuationIntegral) {
    for (Float tilt : {2.0f, 4.0f})
        for (double theta_o : {0.0, 40.0, -75.0}) {
            const Bcsdf models[] = {
                thread({0.2f, 0.5f, 0.2f}, RGB(0), tilt),
                thread({0.2f, 0.5f, 0.2f}, RGB(0.2f, 0.6f, 1.5f), tilt),
                thread({0.4f, 0.8f, 0.4f}, RGB(0), tilt)};
            for (const Bcsdf& m : models) {
                const Spectrum<double, 3> exact = albedo_from_attenuation(m, theta_o);
                for (auto e : {FurnaceEstimator::Sampled, FurnaceEstimator::Uniform}) {
                    FurnaceResult r = directional_albedo(m, options(theta_o, 1 << 18, e));
                    for (int c = 0; c < 3; ++c) {
                        EXPECT_NEAR(r.albedo[c], exact[c], 4 * r.std_error[c] + 1e-4)
                            << "tilt " << tilt << " theta_o " << theta_o << " channel "
                            << c;
                        EXPECT_LE(r.albedo[c], 1 + 4 * r.std_error[c] + 1e-4);
                    }
                }
            }
            EXPECT_NEAR(albedo_from_attenuation(models[0], theta_o)[0], 0.9, 1e-6);
            EXPECT_NEAR(albedo_from_attenuation(models[2], theta_o)[0], 1, 1e-6);
        }
}

TEST(Furnace, ResultDependsOnTheSeedAloneNotOnThreads) {
    Bcsdf m = chiang(0.3f, 0.6f, RGB(0.3f, 0.5f, 0.9f));
    auto o = options(20, 200000, FurnaceEstimator::Uniform);
    set_thread_count(1);
    FurnaceResult one = directional_albedo(m, o);
    set_thread_count(2);
    FurnaceResult two = directional_albedo(m, o);
    set_thread_count(0);
    EXPECT_EQ(one.albedo, two.albedo);  // bitwise
    EXPECT_EQ(one.std_error, two.std_error);
    o.seed = 18;
    EXPECT_NE(directional_albedo(m, o).albedo, one.albedo);
}

TEST(Furnace, RejectsBadOptions) {
    Bcsdf m = chiang(0.3f, 0.3f, RGB(0));
    EXPECT_THROW(directional_albedo(m, options(90, 100, FurnaceEstimator::Sampled)),
                 Error);
    EXPECT_THROW(
        directional_albedo(m, options(std::nan(""), 100, FurnaceEstimator::Sampled)),
        Error);
    EXPECT_THROW(directional_albedo(m, options(0, 0, FurnaceEstimator::Sampled)), Error);
}

}  // namespace loom::fiber
