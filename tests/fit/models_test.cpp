#include <cmath>
#include <map>
#include <numeric>
#include <string>

#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/fit/fitter.h>
#include <loom/math/autodiff.h>

namespace loom::fit {
namespace {

using D = Dual<MaxParameters>;

AzimuthalModel make_model(ModelKind kind, bool joint, std::vector<double> thetas) {
    std::vector<AzimuthalGeometry> g;
    std::vector<TargetSummary> s;
    for (double t : thetas) {
        g.emplace_back(t, 1.55, 72, 60);
        s.push_back({0.6, 0.3, 0.2});
    }
    return AzimuthalModel(kind, joint, std::move(g), s);
}

/// Parameter values a little away from the initial guesses, inside every bound.
std::vector<double> probe_values(const AzimuthalModel& m) {
    std::vector<double> x;
    for (const ParameterSpec& p : m.parameters()) {
        double v = p.initial;
        if (p.hi < Infinity)
            v = p.lo + 0.37 * (p.hi - p.lo);
        else if (p.lo > -Infinity)
            v = p.lo + 0.8 * (p.initial - p.lo) + 0.05;
        else
            v = p.initial + 0.1;
        x.push_back(v);
    }
    return x;
}

void expect_gradients_match(const AzimuthalModel& m) {
    std::vector<double> x = probe_values(m);
    std::vector<D> xd;
    for (size_t i = 0; i < x.size(); ++i)
        xd.push_back(make_variable<MaxParameters>(x[i], int(i)));
    for (size_t a = 0; a < m.geometries().size(); ++a) {
        std::vector<D> c = m.curve(std::span<const D>(xd), int(a));
        std::vector<double> plain = m.curve(std::span<const double>(x), int(a));
        for (size_t i = 0; i < x.size(); ++i) {
            std::vector<double> xp = x, xm = x;
            const double e = 1e-6 * std::max(1.0, std::abs(x[i]));
            xp[i] += e;
            xm[i] -= e;
            std::vector<double> cp = m.curve(std::span<const double>(xp), int(a));
            std::vector<double> cm = m.curve(std::span<const double>(xm), int(a));
            for (size_t j = 0; j < c.size(); ++j) {
                EXPECT_DOUBLE_EQ(c[j].value(), plain[j]);
                double fd = (cp[j] - cm[j]) / (2 * e);
                EXPECT_NEAR(c[j].derivatives()[long(i)], fd, 1e-5 * std::abs(fd) + 1e-7)
                    << model_name(m.kind()) << " " << m.parameters()[i].name << " bin "
                    << j;
            }
        }
    }
}

TEST(Models, ThreadGradientsMatchFiniteDifferences) {
    expect_gradients_match(make_model(ModelKind::Thread, false, {20}));
}
TEST(Models, JointThreadGradientsMatchFiniteDifferences) {
    expect_gradients_match(make_model(ModelKind::Thread, true, {0, 45}));
}
TEST(Models, ZhuGradientsMatchFiniteDifferences) {
    expect_gradients_match(make_model(ModelKind::ZhuLike, false, {0}));
    expect_gradients_match(make_model(ModelKind::ZhuImproved, true, {10, 50}));
}

// Every model's curve integrates to the energy its lobes carry: for the thread,
// lambda_0 + (lambda_1 + lambda_2) mean_h T_r.
TEST(Models, ThreadCurveIntegratesToItsLobeEnergy) {
    AzimuthalModel m = make_model(ModelKind::Thread, false, {30});
    std::vector<double> x = {0.1, 0.5, 0.2, 0.4, 0.3, 0.6, 0.8};
    std::vector<double> c = m.curve(std::span<const double>(x), 0);
    const AzimuthalGeometry& g = m.geometries()[0];
    double mean_t = 0;
    for (double l : g.chord) mean_t += std::exp(-0.8 * l) / double(g.chord.size());
    double integral = std::accumulate(c.begin(), c.end(), 0.0) * g.bin_width;
    EXPECT_NEAR(integral, 0.1 + 0.7 * mean_t, 1e-12);
}

TEST(Models, TheZhuLikeModelIsUniformInTheBackHalfPlane) {
    // With the widest fiber lobes the fiber part is nearly flat; the aggregated lobe adds
    // the same density to every back bin.
    AzimuthalModel m = make_model(ModelKind::ZhuLike, false, {0});
    std::vector<double> without = {0.5, 0.5, 1e-9}, with = {0.5, 0.5, 0.9};
    std::vector<double> c0 = m.curve(std::span<const double>(without), 0);
    std::vector<double> c1 = m.curve(std::span<const double>(with), 0);
    const int n = int(c0.size());
    double back = c1[0] - c0[0];
    EXPECT_GT(back, 0);
    for (int k = 0; k < n; ++k) {
        double phi = -Pi + (k + 0.5) * 2 * Pi / n;
        EXPECT_NEAR(c1[k] - c0[k], std::abs(phi) > PiOver2 ? back : 0.0, 1e-12) << k;
    }
}

TEST(Models, ParsesNamesAndRejectsOthers) {
    for (ModelKind k : {ModelKind::Thread, ModelKind::ZhuLike, ModelKind::ZhuImproved})
        EXPECT_EQ(parse_model(model_name(k)), k);
    EXPECT_THROW(parse_model("marschner"), Error);
}

}  // namespace
}  // namespace loom::fit

namespace loom::fit {
namespace {

AzimuthalModel make_3d_model(bool joint, std::vector<double> thetas, int theta_bins) {
    std::vector<AzimuthalGeometry> g;
    std::vector<TargetSummary> s;
    for (double t : thetas) {
        g.emplace_back(t, 1.55, 36, 40);
        s.push_back({0.6, 0.3, 0.2});
    }
    return AzimuthalModel(ModelKind::Thread, joint, std::move(g), s, theta_bins);
}

TEST(Models, Sim3dCurvesFactorIntoLongitudinalAndAzimuthalParts) {
    AzimuthalModel m3 = make_3d_model(false, {30}, 45);
    AzimuthalModel m2 = make_model(ModelKind::Thread, false, {30});
    ASSERT_EQ(m3.parameters().size(), m2.parameters().size() + 4);
    EXPECT_EQ(m3.parameters()[m3.parameters().size() - 2].name, "alpha_2");
    EXPECT_EQ(m3.parameters().back().name, "tilt");
    std::vector<double> x = {0.1, 0.5, 0.2, 0.4, 0.3, 0.6, 0.8, 0.2, 0.3, 0.5, 0.0};
    std::vector<double> c3 = m3.curve(std::span<const double>(x), 0);
    ASSERT_EQ(c3.size(), 45u * 36u);
    // Summed over theta_o the sim3d curve is the azimuthal one (of the same bins).
    AzimuthalModel m2b = [&] {
        std::vector<AzimuthalGeometry> g{AzimuthalGeometry(30, 1.55, 36, 40)};
        std::vector<TargetSummary> s{{0.6, 0.3, 0.2}};
        return AzimuthalModel(ModelKind::Thread, false, g, s);
    }();
    std::vector<double> x2(x.begin(), x.end() - 4);
    std::vector<double> c2 = m2b.curve(std::span<const double>(x2), 0);
    for (int k = 0; k < 36; ++k) {
        double sum = 0;
        for (int t = 0; t < 45; ++t) sum += c3[t * 36 + k] * Pi / 45;
        EXPECT_NEAR(sum, c2[k], 2e-4 * c2[k]) << k;
    }
    // The longitudinal peak sits on the specular cone theta_o = -theta_i = -30 deg.
    auto peak_deg = [](const std::vector<double>& c) {
        double best = 0;
        int best_t = -1;
        for (int t = 0; t < 45; ++t) {
            double row = 0;
            for (int k = 0; k < 36; ++k) row += c[t * 36 + k];
            if (row > best) best = row, best_t = t;
        }
        return -90 + (best_t + 0.5) * 4;
    };
    EXPECT_NEAR(peak_deg(c3), -30, 4.0);
    // With R carrying most of the energy, a tilt of 6 degrees moves the peak as
    // ThreadBcsdf moves R: theta_o - 2 tilt mirrors theta_i, theta_o = -30 + 12 deg.
    std::vector<double> r = x;
    r[0] = 0.6, r[1] = 0.05, r[2] = 0.05;
    EXPECT_NEAR(peak_deg(m3.curve(std::span<const double>(r), 0)), -30, 4.0);
    r.back() = 6;
    EXPECT_NEAR(peak_deg(m3.curve(std::span<const double>(r), 0)), -18, 2.0);
}

// thread_params() puts each fitted value where its name says (fiber/thread.h's names,
// sigma_a grey in every channel), whatever the model's order of parameters.
TEST(Models, ThreadParametersGoWhereTheirNamesSay) {
    for (const AzimuthalModel& m :
         {make_model(ModelKind::Thread, false, {30}),
          make_model(ModelKind::Thread, true, {0, 40}), make_3d_model(false, {20}, 18)}) {
        const std::vector<double> x = probe_values(m);
        const fiber::ThreadParams<double, 3> t = m.thread_params(x, 0.27);
        const fiber::ScaleForm form =
            m.joint() ? fiber::ScaleForm::Eq5 : fiber::ScaleForm::Constant;
        EXPECT_EQ(t.scale.form, form);
        EXPECT_EQ(t.eta, 1.55);
        std::map<std::string, double> by_name;
        for (size_t i = 0; i < x.size(); ++i) by_name[m.parameters()[i].name] = x[i];
        const Spectrum<double, 3> grey(by_name.at("sigma_a"));
        EXPECT_EQ(t.sigma_a, grey);
        fiber::ThreadParams<double, 3> copy = t;
        fiber::for_each_free_param(copy, [&](const fiber::ParamInfo& p, double value) {
            const auto fitted = by_name.find(std::string(p.name));
            if (fitted != by_name.end())
                EXPECT_EQ(value, fitted->second) << p.name;
            else if (p.name.starts_with("alpha_"))
                EXPECT_EQ(value, 0.27) << p.name;  // not fitted by azimuthal targets
            else if (p.name == "tilt")
                EXPECT_EQ(value, 0.0);  // nor is the tilt
            else
                EXPECT_TRUE(p.name.starts_with("sigma_a_")) << p.name;
        });
    }
}

TEST(Models, Sim3dGradientsMatchFiniteDifferences) {
    expect_gradients_match(make_3d_model(false, {20}, 18));
    expect_gradients_match(make_3d_model(true, {0, 40}, 18));
}

}  // namespace
}  // namespace loom::fit
