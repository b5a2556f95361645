#include <cmath>

#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/core/parallel.h>
#include <loom/core/rng.h>
#include <loom/fiber/furnace.h>
#include <loom/fit/fitter.h>
#include <loom/sim2d/simulation.h>

namespace loom::fit {
namespace {

constexpr int Bins = 90, Heights = 200;

/// The curve the model itself gives for \p x: a target a perfect fit reproduces.
std::vector<FitTarget> model_targets(ModelKind kind, bool joint,
                                     const std::vector<double>& thetas,
                                     const std::vector<double>& x) {
    std::vector<AzimuthalGeometry> g;
    std::vector<TargetSummary> s;
    for (double t : thetas) {
        g.emplace_back(t, 1.55, Bins, Heights);
        s.emplace_back();
    }
    AzimuthalModel m(kind, joint, g, s);
    std::vector<FitTarget> targets;
    for (size_t a = 0; a < thetas.size(); ++a)
        targets.push_back({thetas[a], m.curve(std::span<const double>(x), int(a))});
    return targets;
}

FitOptions options(ModelKind kind, bool joint) {
    FitOptions o;
    o.model = kind;
    o.joint = joint;
    o.heights = Heights;
    o.adam.tolerance = 1e-7;
    o.adam.patience = 100;
    o.adam.max_iterations = 6000;
    return o;
}

TEST(Fitter, RecoversThreadParametersFromItsOwnCurve) {
    // lambda_0..2, beta_0..2, sigma_a. Lobes narrow enough to be told apart: with wide
    // ones, different parameters give nearly the same curve.
    const std::vector<double> truth = {0.15, 0.5, 0.3, 0.3, 0.2, 0.25, 0.6};
    TargetGroup group;
    group.sigma_a_guess = 0.2;
    group.angles = model_targets(ModelKind::Thread, false, {25}, truth);
    // lambda_1,2 and sigma_a trade off along a shallow valley (T_r varies little over h):
    // run Adam to a tight plateau.
    FitOptions o = options(ModelKind::Thread, false);
    o.adam.tolerance = 1e-9;
    o.adam.patience = 300;
    o.adam.lr_reductions = 4;
    o.adam.max_iterations = 40000;
    std::vector<FitResult> r = fit_groups({group}, o);
    ASSERT_EQ(r.size(), 1u);
    EXPECT_LT(r[0].angles[0].relative_l2, 2e-3);
    for (size_t i = 0; i < truth.size(); ++i)
        EXPECT_NEAR(r[0].values[i], truth[i], 0.03 * truth[i]) << r[0].parameters[i].name;
    ASSERT_TRUE(r[0].thread);
    EXPECT_DOUBLE_EQ(r[0].thread->scale.lambda[1], r[0].values[1]);
}

TEST(Fitter, JointFitReproducesEq5Curves) {
    // r0a r0b r0c r1a r2a r2b r2c, beta_0..2, sigma_a
    const std::vector<double> truth = {0.05, -0.1, 0.2,  0.6, 2.0, 1.5,
                                       0.05, 0.5,  0.35, 0.6, 0.4};
    TargetGroup group;
    group.sigma_a_guess = 0.3;
    group.angles = model_targets(ModelKind::Thread, true, {0, 30, 60}, truth);
    std::vector<FitResult> r = fit_groups({group}, options(ModelKind::Thread, true));
    ASSERT_EQ(r.size(), 1u);
    ASSERT_EQ(r[0].angles.size(), 3u);
    for (const AngleFit& a : r[0].angles) EXPECT_LT(a.relative_l2, 1e-2) << a.theta_i_deg;
    ASSERT_TRUE(r[0].thread);
    EXPECT_EQ(r[0].thread->scale.form, fiber::ScaleForm::Eq5);
}

TEST(Fitter, TheZhuLikeModelCannotFollowAThreadCurve) {
    const std::vector<double> truth = {0.15, 0.5, 0.3, 0.45, 0.3, 0.55, 0.6};
    TargetGroup group;
    group.angles = model_targets(ModelKind::Thread, false, {0}, truth);
    FitOptions o = options(ModelKind::ZhuLike, false);
    o.adam.max_iterations = 1500;
    double zhu = fit_groups({group}, o)[0].angles[0].relative_l2;
    o.model = ModelKind::ZhuImproved;
    double improved = fit_groups({group}, o)[0].angles[0].relative_l2;
    EXPECT_GT(zhu, 0.05);
    EXPECT_LT(improved, zhu);
}

TEST(Fitter, NoisyFitsAreDeterministicForASeedAtAnyThreadCount) {
    const std::vector<double> truth = {0.15, 0.5, 0.3, 0.45, 0.3, 0.55, 0.6};
    TargetGroup group;
    for (double theta : {10.0, 40.0})
        group.angles.push_back(
            model_targets(ModelKind::Thread, false, {theta}, truth)[0]);
    Rng rng(11, 0);
    for (FitTarget& t : group.angles)
        for (double& v : t.intensity) v *= 1 + 0.1 * (rng.uniform_double() - 0.5);
    FitOptions o = options(ModelKind::Thread, false);
    o.adam.max_iterations = 400;
    o.seed = 5;
    set_thread_count(1);
    std::vector<FitResult> one = fit_groups({group}, o);
    set_thread_count(2);
    std::vector<FitResult> two = fit_groups({group}, o);
    set_thread_count(0);
    ASSERT_EQ(one.size(), 2u);
    ASSERT_EQ(two.size(), 2u);
    for (size_t f = 0; f < 2; ++f) {
        EXPECT_EQ(one[f].values, two[f].values);
        EXPECT_EQ(one[f].restart, two[f].restart);
        EXPECT_EQ(one[f].iterations, two[f].iterations);
    }
}

TEST(Fitter, RejectsMalformedTargets) {
    TargetGroup group;
    group.angles = {{0, std::vector<double>(90, 0.0)}};
    EXPECT_THROW(fit_groups({group}, options(ModelKind::Thread, false)), Error);
    group.angles = {{0, std::vector<double>(90, 0.1)},
                    {10, std::vector<double>(80, 0.1)}};
    EXPECT_THROW(fit_groups({group}, options(ModelKind::Thread, true)), Error);
    group.angles = {{0, std::vector<double>(90, 0.1)}};
    group.angles[0].intensity[3] = std::nan("");
    EXPECT_THROW(fit_groups({group}, options(ModelKind::Thread, false)), Error);
    EXPECT_THROW(fit_groups({}, options(ModelKind::Thread, false)), Error);
}

TEST(Fitter, ATargetWhoseNormOverflowsIsRejected) {
    // One bin of 1e308 is finite, its square is not: the loss (divided by the squared
    // norm) would be NaN and the fit dropped, which the CLI took for an interruption.
    TargetGroup group;
    group.angles = {{0, std::vector<double>(90, 0.1)}};
    group.angles[0].intensity[45] = 1e308;
    FitOptions o = options(ModelKind::Thread, false);
    o.adam.max_iterations = 10;
    try {
        fit_groups({group}, o);
        ADD_FAILURE() << "no Error thrown";
    } catch (const Error& e) {
        EXPECT_EQ(e.message(),
                  "target at theta_i = 0 has bins too large for a fit: the sum of their "
                  "squares overflows a double (largest bin 1e+308)");
    }
    // A finite norm passes the check; a fit that then diverges (this bin of 1e100 sends
    // every restart to a non-finite loss) is an Error too, not a fit left out.
    group.angles[0].intensity[45] = 1e100;
    try {
        fit_groups({group}, o);
        ADD_FAILURE() << "no Error thrown";
    } catch (const Error& e) {
        EXPECT_EQ(e.message(),
                  "the fit of the target at theta_i = 0 (sigma_a = 0) ended with a "
                  "non-finite loss in every restart");
    }
}

// The supplement's energy test (Fig. 9): the thread BCSDF fitted to the non-absorbing
// multi-fiber simulation never scatters more than it receives, at any theta_o, and it
// keeps the energy the simulation scattered.
TEST(Fitter, ModelFittedToTheNonAbsorbingSimulationConservesEnergy) {
    sim2d::Sim2dParams p;
    p.fibers = sim2d::FiberSource::Random;
    p.fiber_radii = {2};
    p.configs = 8;
    p.rays = 40000;
    p.bins = Bins;
    p.theta_i_deg = {0, 30, 60};
    p.seed = 3;
    sim2d::Sim2dRun run = sim2d::simulate(p);
    TargetGroup group;
    group.sigma_a_guess = 0.01;
    for (const sim2d::Sim2dResult& r : run.results)
        group.angles.push_back({r.theta_i_deg, r.intensity});

    for (bool joint : {false, true}) {
        FitOptions o = options(ModelKind::Thread, joint);
        o.adam.max_iterations = 1500;
        o.adam.tolerance = 1e-5;
        std::vector<FitResult> fits = fit_groups({group}, o);
        for (const FitResult& f : fits) {
            for (size_t a = 0; a < f.angles.size(); ++a) {
                // The fitted curve keeps the simulated energy (within 2 %).
                double model = 0, target = 0;
                const auto& t =
                    joint ? run.results[a] : run.results[size_t(&f - &fits[0])];
                for (int k = 0; k < Bins; ++k) {
                    model += f.angles[a].curve[k] * 2 * Pi / Bins;
                    target += t.intensity[k] * 2 * Pi / Bins;
                }
                EXPECT_NEAR(model, target, 0.02 * target) << "joint " << joint;
            }
            fiber::ThreadParams<Float, 3> tp = fiber::cast_params<Float>(*f.thread);
            fiber::Bcsdf model = fiber::ThreadBcsdf<Float, 3>(tp);
            for (double theta : {0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 85.0}) {
                fiber::FurnaceOptions fo;
                fo.theta_o_deg = theta;
                fo.samples = 1 << 16;
                fiber::FurnaceResult albedo = fiber::directional_albedo(model, fo);
                EXPECT_LE(albedo.albedo[0], 1 + 4 * albedo.std_error[0] + 1e-4)
                    << "joint " << joint << " theta " << theta;
            }
        }
    }
}

}  // namespace
}  // namespace loom::fit

namespace loom::fit {
namespace {

// sim3d targets: the longitudinal roughnesses alpha_p and the tilt are fitted with the
// rest.
TEST(Fitter, RecoversLongitudinalRoughnessAndTiltFromASim3dCurve) {
    const int theta_bins = 30;
    // lambda_0..2, beta_0..2, sigma_a, alpha_0..2, tilt
    const std::vector<double> truth = {0.15, 0.5,  0.3,  0.3, 0.2, 0.25,
                                       0.6,  0.15, 0.35, 0.6, 3.0};
    std::vector<AzimuthalGeometry> g{AzimuthalGeometry(30, 1.55, 36, 100)};
    std::vector<TargetSummary> s(1);
    AzimuthalModel m(ModelKind::Thread, false, g, s, theta_bins);
    TargetGroup group;
    group.sigma_a_guess = 0.3;
    group.angles.push_back({30, m.curve(std::span<const double>(truth), 0), theta_bins});
    FitOptions o = options(ModelKind::Thread, false);
    o.heights = 100;
    o.adam.max_iterations = 3000;
    std::vector<FitResult> r = fit_groups({group}, o);
    ASSERT_EQ(r.size(), 1u);
    EXPECT_LT(r[0].angles[0].relative_l2, 1e-2);
    for (size_t i = 7; i < 10; ++i)
        EXPECT_NEAR(r[0].values[i], truth[i], 0.1 * truth[i]) << r[0].parameters[i].name;
    ASSERT_EQ(r[0].parameters[10].name, "tilt");
    EXPECT_NEAR(r[0].values[10], truth[10], 0.3);
    ASSERT_TRUE(r[0].thread);
    EXPECT_DOUBLE_EQ(r[0].thread->beta_m[1], r[0].values[8]);
    EXPECT_DOUBLE_EQ(r[0].thread->tilt, r[0].values[10]);
    EXPECT_EQ(r[0].angles[0].theta_bins, theta_bins);

    // Zhu baselines take azimuthal targets only.
    o.model = ModelKind::ZhuLike;
    EXPECT_THROW(fit_groups({group}, o), Error);
}

}  // namespace
}  // namespace loom::fit
