// read_sim2d_file: what sim2d_to_json writes reads back bit for bit, and every malformed
// file is a loom::Error that names the file.

#include <bit>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/io/schemas/sim2d_json.h>

#include "support/temp_dir.h"

namespace loom::io {
namespace {

using test::TempDir;

std::vector<std::uint64_t> bits(const std::vector<double>& v) {
    std::vector<std::uint64_t> b;
    for (double x : v) b.push_back(std::bit_cast<std::uint64_t>(x));
    return b;
}
std::uint64_t bits(double x) {
    return std::bit_cast<std::uint64_t>(x);
}

/// Every field the reader returns equals the one the simulation produced, bit for bit.
void expect_same(const Sim2dFile& file, const sim2d::Sim2dParams& p,
                 const sim2d::Sim2dRun& run, double thread_radius) {
    EXPECT_EQ(bits(file.thread_radius), bits(thread_radius));
    EXPECT_EQ(bits(file.eta), bits(p.eta));
    EXPECT_EQ(file.bins, p.bins);
    EXPECT_EQ(file.complete, run.complete);
    ASSERT_EQ(file.results.size(), run.results.size());
    for (size_t i = 0; i < run.results.size(); ++i) {
        SCOPED_TRACE("result " + std::to_string(i));
        const sim2d::Sim2dResult &a = file.results[i], &b = run.results[i];
        EXPECT_EQ(a.fiber_radius.has_value(), b.fiber_radius.has_value());
        if (a.fiber_radius && b.fiber_radius) {
            EXPECT_EQ(bits(*a.fiber_radius), bits(*b.fiber_radius));
        }
        EXPECT_EQ(bits(a.theta_i_deg), bits(b.theta_i_deg));
        EXPECT_EQ(bits(a.sigma_a), bits(b.sigma_a));
        EXPECT_EQ(bits(a.intensity), bits(b.intensity));
        EXPECT_EQ(bits(a.unscattered), bits(b.unscattered));
        EXPECT_EQ(bits(a.absorbed), bits(b.absorbed));
        EXPECT_EQ(bits(a.lost), bits(b.lost));
        EXPECT_EQ(bits(a.mean_fibers), bits(b.mean_fibers));
        EXPECT_EQ(bits(a.packing_fraction), bits(b.packing_fraction));
        EXPECT_EQ(a.rays, b.rays);
        EXPECT_GT(a.rays, 0);
    }
}

Sim2dFile write_and_read(const TempDir& dir, const sim2d::Sim2dParams& p,
                         const std::string& label, const sim2d::Sim2dRun& run) {
    return read_sim2d_file(dir.write("run.json", sim2d_to_json(p, label, run).dump()));
}

sim2d::Sim2dParams single_params() {
    sim2d::Sim2dParams p;
    p.fibers = sim2d::FiberSource::Single;
    p.thread_radius = 8;
    p.eta = 1.6;
    p.rays = 400;
    p.bins = 36;
    p.sigma_a = {0, 0.1};
    p.theta_i_deg = {0, 30};
    p.seed = 5;
    return p;
}

}  // namespace

TEST(Sim2dRead, SingleCircleRoundTripsBitForBit) {
    TempDir dir("sim2d_read_single");
    const sim2d::Sim2dParams p = single_params();
    const sim2d::Sim2dRun run = sim2d::simulate(p);
    ASSERT_EQ(run.results.size(), 4u);
    const Sim2dFile file = write_and_read(dir, p, "single", run);
    expect_same(file, p, run, 8);
    // Nesting order theta_i, then sigma_a; no fiber radius for the single circle.
    EXPECT_FALSE(file.results[0].fiber_radius);
    EXPECT_EQ(file.results[1].sigma_a, 0.1);
    EXPECT_EQ(file.results[2].theta_i_deg, 30);
    EXPECT_TRUE(file.complete);

    // Pretty-printed text reads the same.
    const Sim2dFile pretty = read_sim2d_file(
        dir.write("pretty.json", sim2d_to_json(p, "single", run).dump(2)));
    expect_same(pretty, p, run, 8);
}

TEST(Sim2dRead, RandomRunKeepsFiberRadiiAndPackingFractions) {
    TempDir dir("sim2d_read_random");
    sim2d::Sim2dParams p;
    p.fibers = sim2d::FiberSource::Random;
    p.fiber_radii = {2, 3};
    p.configs = 2;
    p.attempts = 2000;
    p.rays = 300;
    p.bins = 24;
    p.sigma_a = {0, 0.2};
    p.theta_i_deg = {10};
    p.seed = 11;
    const sim2d::Sim2dRun run = sim2d::simulate(p);
    ASSERT_EQ(run.results.size(), 4u);
    const Sim2dFile file = write_and_read(dir, p, "random", run);
    expect_same(file, p, run, p.thread_radius);
    const double radii[] = {2, 2, 3, 3};
    for (size_t i = 0; i < 4; ++i) {
        ASSERT_TRUE(file.results[i].fiber_radius) << i;
        EXPECT_EQ(*file.results[i].fiber_radius, radii[i]);
        EXPECT_GT(file.results[i].packing_fraction, 0);
        EXPECT_GT(file.results[i].mean_fibers, 1);
    }
}

TEST(Sim2dRead, GivenSectionTakesTheBoundaryAsThreadRadius) {
    TempDir dir("sim2d_read_given");
    sim2d::Sim2dParams p;
    p.fibers = sim2d::FiberSource::Given;
    p.given.boundary_radius = 5;
    p.given.fibers = {{-2, 0, 1.5}, {2, 0, 1.5}};
    p.thread_radius = 99;  // ignored for a given section
    p.rays = 300;
    p.bins = 16;
    const sim2d::Sim2dRun run = sim2d::simulate(p);
    const Sim2dFile file = write_and_read(dir, p, "circles.txt", run);
    expect_same(file, p, run, 5);
    ASSERT_EQ(file.results.size(), 1u);
    EXPECT_FALSE(file.results[0].fiber_radius);
}

TEST(Sim2dRead, IncompleteRunReadsAsIncomplete) {
    TempDir dir("sim2d_read_incomplete");
    const sim2d::Sim2dParams p = single_params();
    sim2d::Sim2dRun run = sim2d::simulate(p);
    run.complete = false;
    const Sim2dFile file = write_and_read(dir, p, "single", run);
    EXPECT_FALSE(file.complete);
    expect_same(file, p, run, 8);
}

TEST(Sim2dRead, OptionalResultFieldsMayBeAbsent) {
    TempDir dir("sim2d_read_optional");
    const sim2d::Sim2dParams p = single_params();
    const sim2d::Sim2dRun run = sim2d::simulate(p);
    nlohmann::json doc = nlohmann::json::parse(sim2d_to_json(p, "single", run).dump());
    for (const char* key : {"lobes", "unscattered", "absorbed", "lost", "mean_fibers",
                            "packing_fraction", "rays", "fiber_radius"})
        doc["results"][0].erase(key);
    const Sim2dFile file = read_sim2d_file(dir.write("minimal.json", doc.dump()));
    ASSERT_EQ(file.results.size(), 4u);
    const sim2d::Sim2dResult& r = file.results[0];
    EXPECT_FALSE(r.fiber_radius);
    EXPECT_EQ(r.unscattered, 0);
    EXPECT_EQ(r.packing_fraction, 0);
    EXPECT_EQ(r.rays, 0);
    EXPECT_EQ(bits(r.intensity), bits(run.results[0].intensity));
}

TEST(Sim2dRead, MalformedFilesThrowErrorsThatNameTheFile) {
    TempDir dir("sim2d_read_malformed");
    const sim2d::Sim2dParams p = single_params();
    const sim2d::Sim2dRun run = sim2d::simulate(p);
    const nlohmann::json valid =
        nlohmann::json::parse(sim2d_to_json(p, "single", run).dump());

    int n = 0;
    // Reads \p text from a file of its own; expects an Error naming that file (and
    // \p place after it, if given) whose message holds \p fragment.
    auto expect_error = [&](const std::string& text, const std::string& fragment,
                            const std::string& place = "") {
        const std::filesystem::path path =
            dir.write("bad" + std::to_string(n++) + ".json", text);
        SCOPED_TRACE(fragment + " <- " + text.substr(0, 120));
        try {
            read_sim2d_file(path);
            ADD_FAILURE() << "no error";
        } catch (const Error& e) {
            EXPECT_EQ(e.where().rfind(path.string(), 0), 0u) << e.what();
            if (!place.empty()) {
                EXPECT_NE(e.where().find(place), std::string::npos) << e.what();
            }
            EXPECT_NE(e.message().find(fragment), std::string::npos) << e.what();
        } catch (const std::exception& e) {
            ADD_FAILURE() << "not a loom::Error: " << e.what();
        }
    };
    auto mutated = [&](const std::function<void(nlohmann::json&)>& change) {
        nlohmann::json doc = valid;
        change(doc);
        return doc.dump();
    };
    // A number no double holds, at the place of the marker value.
    auto overflowing = [&](const std::function<void(nlohmann::json&)>& mark) {
        std::string text = mutated(mark);
        const std::string marker = "12345.678";
        const size_t at = text.find(marker);
        EXPECT_NE(at, std::string::npos);
        return text.replace(at, marker.size(), "1e999");
    };

    // The valid document itself reads.
    EXPECT_NO_THROW(read_sim2d_file(dir.write("valid.json", valid.dump())));

    // Missing file.
    {
        const std::filesystem::path missing = "/no/such/dir/target.json";
        try {
            read_sim2d_file(missing);
            ADD_FAILURE() << "no error for a missing file";
        } catch (const Error& e) {
            EXPECT_EQ(e.where(), missing.string());
            EXPECT_NE(e.message().find("cannot open"), std::string::npos) << e.what();
        }
    }
    // Not JSON.
    expect_error("", "not valid JSON");
    expect_error("{\"schema\": \"loom.sim2d/1\", ", "not valid JSON");
    expect_error("loom.sim2d/1", "not valid JSON");
    // Wrong schema.
    expect_error("[1, 2]", "schema");
    expect_error("{}", "schema");
    expect_error(mutated([](auto& d) { d["schema"] = "loom.sim2d/2"; }), "schema");
    expect_error(mutated([](auto& d) { d["schema"] = "loom.fit/1"; }), "schema");
    expect_error(mutated([](auto& d) { d["schema"] = 1; }), "schema");
    expect_error(mutated([](auto& d) { d.erase("schema"); }), "schema");
    // Top-level fields.
    expect_error(mutated([](auto& d) { d.erase("params"); }), "'params'");
    expect_error(mutated([](auto& d) { d.erase("results"); }), "'results'");
    expect_error(mutated([](auto& d) { d["results"] = {{"a", 1}}; }), "results");
    expect_error(mutated([](auto& d) { d.erase("bins"); }), "'bins'");
    expect_error(mutated([](auto& d) { d["bins"] = "36"; }), "'bins'");
    expect_error(mutated([](auto& d) { d.erase("complete"); }), "'complete'");
    expect_error(mutated([](auto& d) { d["complete"] = "yes"; }), "'complete'");
    // Bins out of range.
    expect_error(mutated([](auto& d) { d["bins"] = 3; }), "bins = 3");
    expect_error(mutated([](auto& d) { d["bins"] = -36; }), "bins = -36");
    expect_error(mutated([](auto& d) { d["bins"] = 100001; }), "bins = 100001");
    // thread_radius and eta.
    expect_error(mutated([](auto& d) { d["params"].erase("thread_radius"); }),
                 "'thread_radius'");
    expect_error(mutated([](auto& d) { d["params"]["thread_radius"] = "8"; }),
                 "'thread_radius'");
    expect_error(mutated([](auto& d) { d["params"]["thread_radius"] = 0; }),
                 "thread_radius");
    expect_error(mutated([](auto& d) { d["params"]["thread_radius"] = -8; }),
                 "thread_radius");
    expect_error(mutated([](auto& d) { d["params"].erase("eta"); }), "'eta'");
    expect_error(mutated([](auto& d) { d["params"]["eta"] = 1.0; }), "eta");
    expect_error(mutated([](auto& d) { d["params"]["eta"] = 4.5; }), "eta");
    // Non-finite numbers: JSON has none; an overflowing literal is not valid JSON, and
    // the null nlohmann writes for a NaN is a wrong type.
    expect_error(overflowing([](auto& d) { d["params"]["thread_radius"] = 12345.678; }),
                 "not valid JSON");
    expect_error(
        overflowing([](auto& d) { d["results"][1]["intensity"][3] = 12345.678; }),
        "not valid JSON");
    expect_error(mutated([](auto& d) { d["results"][1]["intensity"][3] = nullptr; }),
                 "'intensity'", "results[1]");
    expect_error(mutated([](auto& d) { d["params"]["thread_radius"] = nullptr; }),
                 "'thread_radius'");

    // Per result: the place is results[i].
    expect_error(mutated([](auto& d) { d["results"][2]["intensity"].erase(0); }),
                 "35 intensity bins, the file says 36", "results[2]");
    expect_error(mutated([](auto& d) { d["results"][2]["intensity"].push_back(0.0); }),
                 "37 intensity bins", "results[2]");
    expect_error(mutated([](auto& d) { d["results"][1]["intensity"] = "flat"; }),
                 "'intensity'", "results[1]");
    expect_error(mutated([](auto& d) { d["results"][1].erase("intensity"); }),
                 "'intensity'", "results[1]");
    expect_error(mutated([](auto& d) { d["results"][1]["intensity"][0] = -0.5; }),
                 "negative", "results[1]");
    expect_error(mutated([](auto& d) { d["results"][0].erase("theta_i_deg"); }),
                 "'theta_i_deg'", "results[0]");
    expect_error(mutated([](auto& d) { d["results"][0]["theta_i_deg"] = 90; }),
                 "theta_i_deg", "results[0]");
    expect_error(mutated([](auto& d) { d["results"][0].erase("sigma_a"); }), "'sigma_a'",
                 "results[0]");
    expect_error(mutated([](auto& d) { d["results"][0]["sigma_a"] = -0.1; }), "sigma_a",
                 "results[0]");
    expect_error(mutated([](auto& d) { d["results"][0]["fiber_radius"] = 0; }),
                 "fiber_radius", "results[0]");
    expect_error(mutated([](auto& d) { d["results"][0]["fiber_radius"] = "2"; }),
                 "'fiber_radius'", "results[0]");
    expect_error(mutated([](auto& d) { d["results"][3]["unscattered"] = "lots"; }),
                 "'unscattered'", "results[3]");
    expect_error(mutated([](auto& d) { d["results"][3]["packing_fraction"] = nullptr; }),
                 "'packing_fraction'", "results[3]");
    expect_error(mutated([](auto& d) { d["results"][3]["rays"] = "400"; }), "'rays'",
                 "results[3]");
    expect_error(mutated([](auto& d) { d["results"][0] = 5; }), "missing field",
                 "results[0]");
}

}  // namespace loom::io

namespace loom::io {
namespace {

TEST(Sim3dRead, RoughRunRoundTripsWithItsThetaBins) {
    TempDir dir("sim3d_read");
    sim2d::Sim2dParams p = single_params();
    p.theta_bins = 12;
    p.roughness = 0.2;
    const sim2d::Sim2dRun run = sim2d::simulate(p);
    const nlohmann::ordered_json doc = sim2d_to_json(p, "single", run);
    EXPECT_EQ(doc["schema"], "loom.sim3d/1");
    EXPECT_EQ(doc["theta_edges_deg"].size(), 13u);
    EXPECT_EQ(doc["phi_edges_deg"].size(), 37u);
    EXPECT_EQ(doc["results"][0]["intensity"].size(), 12u);     // theta rows
    EXPECT_EQ(doc["results"][0]["intensity"][0].size(), 36u);  // phi bins
    EXPECT_EQ(doc["params"]["roughness"], 0.2);
    const Sim2dFile file = read_sim2d_file(dir.write("run3d.json", doc.dump()));
    EXPECT_EQ(file.theta_bins, 12);
    expect_same(file, p, run, 8);

    // A row of the wrong length, or a missing row, names the file and the result.
    for (int variant = 0; variant < 2; ++variant) {
        nlohmann::json bad = nlohmann::json::parse(doc.dump());
        if (variant == 0)
            bad["results"][1]["intensity"][3].erase(0);
        else
            bad["results"][1]["intensity"].erase(0);
        try {
            read_sim2d_file(dir.write("bad3d.json", bad.dump()));
            ADD_FAILURE() << "variant " << variant << " was accepted";
        } catch (const Error& e) {
            EXPECT_NE(e.where().find("results[1]"), std::string::npos) << e.where();
        }
    }
}

}  // namespace
}  // namespace loom::io
