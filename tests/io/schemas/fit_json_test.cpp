// loom.thread/1 files round-trip and are validated; loom.fit/1 documents describe the
// fits they were made from.

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/io/schemas/fit_json.h>

#include "support/temp_dir.h"

namespace loom::io {
namespace {

using nlohmann::ordered_json;

using test::TempDir;

std::uint64_t bits(double x) {
    return std::bit_cast<std::uint64_t>(x);
}

/// Values that a decimal printer with too few digits would not bring back.
fiber::ThreadParams<double, 3> constant_thread() {
    fiber::ThreadParams<double, 3> t;
    t.eta = 1.61;
    t.sigma_a = Spectrum<double, 3>(0.1, 1.0 / 3, std::nextafter(0.7, 1.0));
    t.beta_m = {0.2, 0.3, 0.45};
    t.beta_n = {0.15, 1.0 / 7, 0.55};
    t.tilt = -2.0 / 3;
    t.scale.form = fiber::ScaleForm::Constant;
    t.scale.lambda = {0.1 / 3, 0.6, std::nextafter(0.2, 0.0)};
    return t;
}

fiber::ThreadParams<double, 3> eq5_thread() {
    fiber::ThreadParams<double, 3> t = constant_thread();
    t.eta = 1.5;
    t.scale.form = fiber::ScaleForm::Eq5;
    t.scale.r0a = -0.05;
    t.scale.r0b = 0.1 / 3;
    t.scale.r0c = 0.2;
    t.scale.r1a = 0.6;
    t.scale.r2a = 2.0 / 3;
    t.scale.r2b = 1.5;
    t.scale.r2c = -1e-3;
    return t;
}

void expect_same(const fiber::ThreadParams<double, 3>& a,
                 const fiber::ThreadParams<double, 3>& b) {
    EXPECT_EQ(bits(a.eta), bits(b.eta));
    EXPECT_EQ(bits(a.tilt), bits(b.tilt));
    for (int i = 0; i < 3; ++i) {
        SCOPED_TRACE(i);
        EXPECT_EQ(bits(a.sigma_a[i]), bits(b.sigma_a[i]));
        EXPECT_EQ(bits(a.beta_m[size_t(i)]), bits(b.beta_m[size_t(i)]));
        EXPECT_EQ(bits(a.beta_n[size_t(i)]), bits(b.beta_n[size_t(i)]));
    }
    ASSERT_EQ(a.scale.form, b.scale.form);
    if (a.scale.form == fiber::ScaleForm::Constant) {
        for (size_t p = 0; p < 3; ++p)
            EXPECT_EQ(bits(a.scale.lambda[p]), bits(b.scale.lambda[p])) << p;
    } else {
        EXPECT_EQ(bits(a.scale.r0a), bits(b.scale.r0a));
        EXPECT_EQ(bits(a.scale.r0b), bits(b.scale.r0b));
        EXPECT_EQ(bits(a.scale.r0c), bits(b.scale.r0c));
        EXPECT_EQ(bits(a.scale.r1a), bits(b.scale.r1a));
        EXPECT_EQ(bits(a.scale.r2a), bits(b.scale.r2a));
        EXPECT_EQ(bits(a.scale.r2b), bits(b.scale.r2b));
        EXPECT_EQ(bits(a.scale.r2c), bits(b.scale.r2c));
    }
}

}  // namespace

TEST(ThreadFile, BothScaleFormsRoundTripExactly) {
    TempDir dir("fit_json_roundtrip");
    const ordered_json source = {{"fit", "F.json"}, {"sim_sigma_a", 0.1}};
    for (const auto& t : {constant_thread(), eq5_thread()}) {
        const bool eq5 = t.scale.form == fiber::ScaleForm::Eq5;
        SCOPED_TRACE(eq5 ? "eq5" : "constant");
        const ordered_json doc = thread_to_json(t, source);
        EXPECT_EQ(doc["schema"], "loom.thread/1");
        EXPECT_EQ(doc["model"], "thread");
        EXPECT_EQ(doc["scale"]["form"], eq5 ? "eq5" : "constant");
        EXPECT_EQ(doc["tilt_deg"], -2.0 / 3);
        EXPECT_EQ(doc["source"], source);
        // Compact and indented text (loom fit writes dump(2)) read the same.
        for (int indent : {-1, 2}) {
            auto path = dir.write(
                std::string(eq5 ? "eq5" : "constant") + std::to_string(indent) + ".json",
                doc.dump(indent));
            expect_same(read_thread_file(path), t);
        }
    }
}

// Files written before the tilt have no tilt_deg: they read as the untilted eq. 4.
TEST(ThreadFile, AFileWithoutTiltReadsAsTiltZero) {
    TempDir dir("fit_json_no_tilt");
    ordered_json doc = thread_to_json(constant_thread(), {});
    doc.erase("tilt_deg");
    fiber::ThreadParams<double, 3> expected = constant_thread();
    expected.tilt = 0;
    expect_same(read_thread_file(dir.write("old.json", doc.dump())), expected);
}

TEST(ThreadFile, MalformedFilesThrowErrorsThatNameTheFile) {
    TempDir dir("fit_json_malformed");
    const nlohmann::json constant =
        nlohmann::json::parse(thread_to_json(constant_thread(), {}).dump());
    const nlohmann::json eq5 =
        nlohmann::json::parse(thread_to_json(eq5_thread(), {}).dump());
    EXPECT_NO_THROW(read_thread_file(dir.write("c.json", constant.dump())));
    EXPECT_NO_THROW(read_thread_file(dir.write("e.json", eq5.dump())));

    int n = 0;
    auto expect_error = [&](const std::string& text, const std::string& fragment) {
        const std::filesystem::path path =
            dir.write("bad" + std::to_string(n++) + ".json", text);
        SCOPED_TRACE(fragment + " <- " + text.substr(0, 160));
        try {
            read_thread_file(path);
            ADD_FAILURE() << "no error";
        } catch (const Error& e) {
            EXPECT_EQ(e.where(), path.string()) << e.what();
            EXPECT_NE(e.message().find(fragment), std::string::npos) << e.what();
        } catch (const std::exception& e) {
            ADD_FAILURE() << "not a loom::Error: " << e.what();
        }
    };
    auto from = [](const nlohmann::json& base,
                   const std::function<void(nlohmann::json&)>& change) {
        nlohmann::json doc = base;
        change(doc);
        return doc.dump();
    };
    auto c = [&](const std::function<void(nlohmann::json&)>& change) {
        return from(constant, change);
    };
    auto e5 = [&](const std::function<void(nlohmann::json&)>& change) {
        return from(eq5, change);
    };

    {
        const std::filesystem::path missing = "/no/such/dir/t.thread.json";
        try {
            read_thread_file(missing);
            ADD_FAILURE() << "no error for a missing file";
        } catch (const Error& e) {
            EXPECT_EQ(e.where(), missing.string());
            EXPECT_NE(e.message().find("cannot open"), std::string::npos) << e.what();
        }
    }
    // Not JSON, or not this schema.
    expect_error("", "not valid JSON");
    expect_error("{\"schema\": \"loom.thread/1\"", "not valid JSON");
    {
        std::string text = c([](auto& d) { d["eta"] = 12345.678; });
        text.replace(text.find("12345.678"), 9, "1e999");
        expect_error(text, "not valid JSON");
    }
    expect_error("[]", "schema");
    expect_error(c([](auto& d) { d["schema"] = "loom.thread/2"; }), "schema");
    expect_error(c([](auto& d) { d["schema"] = "loom.fit/1"; }), "schema");
    expect_error(c([](auto& d) { d["schema"] = 1; }), "schema");
    expect_error(c([](auto& d) { d.erase("schema"); }), "schema");
    // Missing or mistyped fields.
    for (const char* key : {"eta", "sigma_a", "alpha", "beta", "scale"})
        expect_error(c([&](auto& d) { d.erase(key); }),
                     std::string("missing field '") + key + "'");
    expect_error(c([](auto& d) { d["scale"].erase("form"); }), "missing field 'form'");
    expect_error(c([](auto& d) { d["scale"].erase("lambda"); }),
                 "missing field 'lambda'");
    for (const char* key : {"r0a", "r0b", "r0c", "r1a", "r2a", "r2b", "r2c"})
        expect_error(e5([&](auto& d) { d["scale"].erase(key); }),
                     std::string("missing field '") + key + "'");
    expect_error(c([](auto& d) { d["eta"] = "1.55"; }), "'eta'");
    expect_error(c([](auto& d) { d["sigma_a"] = {0.1, 0.2}; }), "'sigma_a' must hold 3");
    expect_error(c([](auto& d) {
                     d["sigma_a"] = {0.1, 0.2, 0.3, 0.4};
                 }),
                 "'sigma_a' must hold 3");
    expect_error(c([](auto& d) { d["sigma_a"] = 0.1; }), "'sigma_a'");
    expect_error(c([](auto& d) { d["sigma_a"] = {0.1, "x", 0.3}; }), "'sigma_a'");
    expect_error(c([](auto& d) { d["beta"] = {0.3, 0.3}; }), "'beta' must hold 3");
    expect_error(c([](auto& d) {
                     d["scale"]["lambda"] = {0.3, 0.3, 0.3, 0.3};
                 }),
                 "'lambda' must hold 3");
    expect_error(e5([](auto& d) { d["scale"]["r2b"] = nullptr; }), "'r2b'");
    // Unknown scale forms.
    expect_error(c([](auto& d) { d["scale"]["form"] = "cubic"; }), "'cubic'");
    expect_error(c([](auto& d) { d["scale"]["form"] = "Constant"; }), "'Constant'");
    expect_error(c([](auto& d) { d["scale"]["form"] = 5; }), "'form'");
    // Out of range, as ThreadBcsdf checks them; the message names the parameter.
    expect_error(c([](auto& d) { d["beta"] = {0.3, 1.5, 0.3}; }), "beta_1 = 1.5");
    expect_error(c([](auto& d) { d["beta"] = {0.3, 0.3, 0.0}; }), "beta_2 = 0");
    expect_error(c([](auto& d) { d["alpha"] = {0.005, 0.3, 0.3}; }), "alpha_0 = 0.005");
    expect_error(c([](auto& d) { d["sigma_a"] = {0.1, -0.1, 0.1}; }), "sigma_a = -0.1");
    expect_error(c([](auto& d) { d["tilt_deg"] = 50; }),
                 "tilt = 50 is outside [-45, 45]");
    expect_error(c([](auto& d) { d["tilt_deg"] = -45.5; }), "tilt = -45.5");
    expect_error(c([](auto& d) { d["tilt_deg"] = "2"; }), "'tilt_deg'");
    expect_error(c([](auto& d) { d["tilt_deg"] = nullptr; }), "'tilt_deg'");
    expect_error(c([](auto& d) { d["eta"] = 0.9; }), "eta = 0.9");
    expect_error(c([](auto& d) { d["eta"] = 5; }), "eta = 5");
    expect_error(c([](auto& d) {
                     d["scale"]["lambda"] = {0.2, -0.1, 0.2};
                 }),
                 "lambda_1 = -0.1");
    expect_error(e5([](auto& d) { d["scale"]["r2b"] = 0; }), "r2b = 0");
    expect_error(e5([](auto& d) { d["scale"]["r2b"] = -1; }), "r2b = -1");
    expect_error(e5([](auto& d) {
                     d["scale"]["r2a"] = -5;
                     d["scale"]["r2b"] = 1;
                 }),
                 "r2a + r2b");
    expect_error(e5([](auto& d) { d["scale"]["r0c"] = 1e4; }), "r0c = 10000");
}

namespace {

constexpr int Bins = 72, Heights = 100;

/// The per-angle thread model's own curve at each of \p thetas for values \p x: targets
/// a fit can match.
std::vector<fit::FitTarget> model_targets(const std::vector<double>& thetas,
                                          const std::vector<double>& x) {
    std::vector<fit::FitTarget> targets;
    for (double theta : thetas) {
        const fit::AzimuthalModel m(fit::ModelKind::Thread, false,
                                    {fit::AzimuthalGeometry(theta, 1.55, Bins, Heights)},
                                    std::vector<fit::TargetSummary>(1));
        targets.push_back({theta, m.curve(std::span<const double>(x), 0)});
    }
    return targets;
}

/// Two thread configurations: r = 2 at two angles, the single circle at one.
std::vector<fit::TargetGroup> groups() {
    std::vector<fit::TargetGroup> g(2);
    g[0].fiber_radius = 2.0;
    g[0].sigma_a = 0.05;
    g[0].sigma_a_guess = 0.5;
    g[0].angles = model_targets({0, 30}, {0.15, 0.5, 0.3, 0.3, 0.2, 0.25, 0.6});
    g[1].sigma_a = 0;
    g[1].sigma_a_guess = 0.01;
    g[1].angles = model_targets({20}, {0.1, 0.7, 0.2, 0.4, 0.3, 0.35, 0.05});
    return g;
}

fit::FitOptions options(fit::ModelKind model, bool joint) {
    fit::FitOptions o;
    o.model = model;
    o.joint = joint;
    o.eta = 1.55;
    o.heights = Heights;
    o.restarts = 2;
    o.seed = 17;
    o.adam.max_iterations = 60;
    return o;
}

std::vector<std::string> expected_names(fit::ModelKind model, bool joint) {
    switch (model) {
        case fit::ModelKind::Thread:
            if (joint)
                return {"r0a", "r0b",    "r0c",    "r1a",    "r2a",    "r2b",
                        "r2c", "beta_0", "beta_1", "beta_2", "sigma_a"};
            return {"lambda_0", "lambda_1", "lambda_2", "beta_0",
                    "beta_1",   "beta_2",   "sigma_a"};
        case fit::ModelKind::ZhuLike:
            return {"sigma_a", "beta", "d_b"};
        case fit::ModelKind::ZhuImproved:
            return {"sigma_a", "beta", "back_energy", "back_width"};
    }
    return {};
}

/// fit_to_json of a real fit, through text, checked against the results and targets.
void check_fit_document(fit::ModelKind model, bool joint) {
    const std::vector<fit::TargetGroup> g = groups();
    const fit::FitOptions o = options(model, joint);
    const std::vector<fit::FitResult> results = fit::fit_groups(g, o);
    const size_t n_fits = joint ? 2 : 3;
    ASSERT_EQ(results.size(), n_fits);

    const FitRunInfo info{"targets/T.json", 1.25, true};
    const ordered_json doc = ordered_json::parse(fit_to_json(results, g, o, info).dump());
    EXPECT_EQ(doc["schema"], "loom.fit/1");
    EXPECT_EQ(doc["model"], fit::model_name(model));
    EXPECT_EQ(doc["mode"], joint ? "joint" : "per-angle");
    EXPECT_EQ(doc["target"], "targets/T.json");
    EXPECT_EQ(doc["complete"], true);
    EXPECT_EQ(doc["seconds"], 1.25);
    const ordered_json& opts = doc["options"];
    EXPECT_EQ(opts["loss"], "relative-l2");
    EXPECT_EQ(opts["eta"], 1.55);
    EXPECT_EQ(opts["heights"], Heights);
    EXPECT_EQ(opts["restarts"], 2);
    EXPECT_EQ(opts["max_iterations"], 60);
    EXPECT_EQ(opts["seed"], 17);

    const ordered_json& fits = doc["fits"];
    ASSERT_TRUE(fits.is_array());
    ASSERT_EQ(fits.size(), n_fits);
    // Group order, then angle order: (group, first angle) of each fit.
    const std::vector<std::pair<int, size_t>> order =
        joint ? std::vector<std::pair<int, size_t>>{{0, 0}, {1, 0}}
              : std::vector<std::pair<int, size_t>>{{0, 0}, {0, 1}, {1, 0}};
    const std::vector<std::string> names = expected_names(model, joint);
    for (size_t i = 0; i < n_fits; ++i) {
        SCOPED_TRACE("fit " + std::to_string(i));
        const ordered_json& f = fits[i];
        const fit::FitResult& r = results[i];
        const auto [group, first_angle] = order[i];
        ASSERT_EQ(r.group, group);
        const fit::TargetGroup& tg = g[size_t(group)];
        if (tg.fiber_radius) {
            EXPECT_EQ(f["fiber_radius"], *tg.fiber_radius);
        } else {
            EXPECT_TRUE(f["fiber_radius"].is_null());
        }
        EXPECT_EQ(f["sigma_a"], tg.sigma_a);

        // Named values, in the specs' order, with their bounds (null: unbounded).
        ASSERT_EQ(f["parameters"].size(), names.size());
        ASSERT_EQ(f["bounds"].size(), names.size());
        ASSERT_EQ(r.parameters.size(), names.size());
        size_t k = 0;
        for (const auto& [name, value] : f["parameters"].items()) {
            EXPECT_EQ(name, names[k]);
            EXPECT_EQ(name, r.parameters[k].name);
            EXPECT_EQ(bits(value.get<double>()), bits(r.values[k])) << name;
            const ordered_json& b = f["bounds"][name];
            ASSERT_EQ(b.size(), 2u) << name;
            const fit::ParameterSpec& spec = r.parameters[k];
            if (std::isfinite(spec.lo)) {
                EXPECT_EQ(b[0], spec.lo) << name;
            } else {
                EXPECT_TRUE(b[0].is_null()) << name;
            }
            if (std::isfinite(spec.hi)) {
                EXPECT_EQ(b[1], spec.hi) << name;
            } else {
                EXPECT_TRUE(b[1].is_null()) << name;
            }
            // Inside its bounds.
            EXPECT_GE(r.values[k], spec.lo) << name;
            EXPECT_LE(r.values[k], spec.hi) << name;
            ++k;
        }
        if (model == fit::ModelKind::Thread) {
            EXPECT_EQ(f["bounds"]["sigma_a"], ordered_json({0.0, nullptr}));
            EXPECT_EQ(f["bounds"]["beta_1"], ordered_json({0.01, 1.0}));
            if (joint) {
                EXPECT_EQ(f["bounds"]["r0a"], ordered_json({nullptr, nullptr}));
                EXPECT_EQ(f["bounds"]["r2b"], ordered_json({1e-3, nullptr}));
            } else {
                EXPECT_EQ(f["bounds"]["lambda_0"], ordered_json({0.0, nullptr}));
            }
        }

        EXPECT_EQ(bits(f["loss"].get<double>()), bits(r.loss));
        EXPECT_EQ(f["iterations"], r.iterations);
        EXPECT_GE(r.iterations, 1);
        EXPECT_LE(r.iterations, 60);
        EXPECT_EQ(f["converged"], r.converged);
        EXPECT_EQ(f["restart"], r.restart);
        EXPECT_GE(r.restart, 0);
        EXPECT_LT(r.restart, 2);
        EXPECT_GE(f["seconds"].get<double>(), 0);

        // One entry per angle of the fit, consistent with its curve and the target.
        const size_t n_angles = joint ? tg.angles.size() : 1;
        ASSERT_EQ(f["angles"].size(), n_angles);
        std::vector<fit::AzimuthalGeometry> geometries;
        for (size_t a = 0; a < n_angles; ++a)
            geometries.emplace_back(tg.angles[first_angle + a].theta_i_deg, o.eta, Bins,
                                    Heights);
        const fit::AzimuthalModel m(model, joint, geometries,
                                    std::vector<fit::TargetSummary>(n_angles));
        double mean_sq = 0;
        for (size_t a = 0; a < n_angles; ++a) {
            SCOPED_TRACE("angle " + std::to_string(a));
            const ordered_json& ja = f["angles"][a];
            const fit::FitTarget& t = tg.angles[first_angle + a];
            EXPECT_EQ(ja["theta_i_deg"], t.theta_i_deg);
            const std::vector<double> curve = ja["curve"].get<std::vector<double>>();
            ASSERT_EQ(curve.size(), size_t(Bins));
            // The model's curve at the fitted values, bit for bit.
            const std::vector<double> again =
                m.curve(std::span<const double>(r.values), int(a));
            for (int j = 0; j < Bins; ++j)
                EXPECT_EQ(bits(curve[size_t(j)]), bits(again[size_t(j)])) << j;
            double sq = 0, norm = 0, max_abs = 0;
            for (int j = 0; j < Bins; ++j) {
                const double d = curve[size_t(j)] - t.intensity[size_t(j)];
                sq += d * d;
                norm += t.intensity[size_t(j)] * t.intensity[size_t(j)];
                max_abs = std::max(max_abs, std::abs(d));
            }
            const double rel = std::sqrt(sq / norm);
            EXPECT_NEAR(ja["relative_l2"].get<double>(), rel, 1e-12 * rel);
            EXPECT_EQ(ja["max_abs"].get<double>(), max_abs);
            EXPECT_GT(rel, 0);
            mean_sq += rel * rel / double(n_angles);
        }
        // The loss is the mean squared relative L2 error at the fitted values.
        EXPECT_NEAR(r.loss, mean_sq, 1e-9 * mean_sq);

        if (model == fit::ModelKind::Thread) {
            ASSERT_TRUE(r.thread);
            EXPECT_EQ(r.thread->scale.form,
                      joint ? fiber::ScaleForm::Eq5 : fiber::ScaleForm::Constant);
        } else {
            EXPECT_FALSE(r.thread);
        }
    }
}

}  // namespace

TEST(FitJson, PerAngleThreadFitDocument) {
    check_fit_document(fit::ModelKind::Thread, false);
}

TEST(FitJson, JointThreadFitDocument) {
    check_fit_document(fit::ModelKind::Thread, true);
}

/// The Error that reading the thread file \p path throws; a test failure if none.
Error thread_file_error(const std::filesystem::path& path) {
    try {
        read_thread_file(path);
    } catch (const Error& e) {
        return e;
    }
    ADD_FAILURE() << "no Error thrown";
    return Error("");
}

TEST(ThreadFile, DeepNestingIsAnErrorNotAStackOverflow) {
    // Every JSON document Loom reads goes through read_json_document, with its limit.
    TempDir dir("fit_json_deep");
    auto nested = [](int depth) {
        return "{\"schema\": \"loom.thread/1\", \"x\": " + std::string(depth, '[')
               + std::string(depth, ']') + "}";
    };
    // 99 arrays inside the document stay within the 100 levels: the schema's own
    // checks come next.
    EXPECT_EQ(
        thread_file_error(dir.write("t.json", nested(99))).message().find("nesting"),
        std::string::npos);
    for (int depth : {100, 100'000}) {
        const Error e = thread_file_error(dir.write("t.json", nested(depth)));
        EXPECT_EQ(e.message(), "nesting deeper than 100 levels") << depth;
        EXPECT_EQ(e.where(), (dir.path() / "t.json").string());
    }
    const Error unreadable = thread_file_error("/proc/self/mem");
    EXPECT_EQ(unreadable.message(), "cannot read the file");
    EXPECT_EQ(unreadable.where(), "/proc/self/mem");
}

TEST(FitJson, ZhuFitDocuments) {
    check_fit_document(fit::ModelKind::ZhuLike, false);
    check_fit_document(fit::ModelKind::ZhuImproved, true);
}

TEST(FitJson, InterruptedRunIsIncomplete) {
    const std::vector<fit::TargetGroup> g = groups();
    const fit::FitOptions o = options(fit::ModelKind::Thread, false);
    std::vector<fit::FitResult> results = fit::fit_groups(g, o);
    results.resize(1);  // what finished before Ctrl-C
    const ordered_json doc = fit_to_json(results, g, o, {"T.json", 0.5, false});
    EXPECT_EQ(doc["complete"], false);
    EXPECT_EQ(doc["fits"].size(), 1u);
}

TEST(FitJson, FittedThreadsRoundTripThroughTheThreadFile) {
    TempDir dir("fit_json_fitted");
    const std::vector<fit::TargetGroup> g = groups();
    for (bool joint : {false, true}) {
        SCOPED_TRACE(joint ? "joint" : "per-angle");
        const std::vector<fit::FitResult> results =
            fit::fit_groups(g, options(fit::ModelKind::Thread, joint));
        ASSERT_FALSE(results.empty());
        for (size_t i = 0; i < results.size(); ++i) {
            ASSERT_TRUE(results[i].thread);
            const auto path = dir.write(
                std::to_string(joint) + "_" + std::to_string(i) + ".thread.json",
                thread_to_json(*results[i].thread, {{"fit", i}}).dump(2));
            expect_same(read_thread_file(path), *results[i].thread);
        }
    }
}

}  // namespace loom::io
