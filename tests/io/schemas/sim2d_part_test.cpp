// read_sim2d_part: a shard's document reads back to the same tallies and parameters, and
// a part that could not come from a trace is an Error naming the file.

#include <functional>
#include <string>
#include <utility>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <loom/core/error.h>
#include <loom/io/schemas/sim2d_json.h>

#include "support/temp_dir.h"

namespace loom::io {
namespace {

using test::TempDir;

sim2d::Sim2dParams single_params() {
    sim2d::Sim2dParams p;
    p.fibers = sim2d::FiberSource::Single;
    p.rays = 3000;
    p.bins = 24;
    p.sigma_a = {0, 0.3};
    p.theta_i_deg = {0, 20};
    p.seed = 12;
    return p;
}

void expect_same(const sim2d::Sim2dTallies& a, const sim2d::Sim2dTallies& b) {
    EXPECT_EQ(a.shard.index, b.shard.index);
    EXPECT_EQ(a.shard.count, b.shard.count);
    EXPECT_EQ(a.complete, b.complete);
    ASSERT_EQ(a.settings.size(), b.settings.size());
    for (std::size_t i = 0; i < a.settings.size(); ++i) {
        EXPECT_EQ(a.settings[i].hist, b.settings[i].hist);
        EXPECT_EQ(a.settings[i].lobe_hist, b.settings[i].lobe_hist);
        EXPECT_EQ(a.settings[i].lost, b.settings[i].lost);
        EXPECT_EQ(a.settings[i].rays, b.settings[i].rays);
        EXPECT_EQ(a.settings[i].unscattered, b.settings[i].unscattered);
    }
    ASSERT_EQ(a.sections.size(), b.sections.size());
    for (std::size_t r = 0; r < a.sections.size(); ++r) {
        ASSERT_EQ(a.sections[r].size(), b.sections[r].size());
        for (std::size_t c = 0; c < a.sections[r].size(); ++c) {
            ASSERT_EQ(a.sections[r][c].has_value(), b.sections[r][c].has_value());
            if (!a.sections[r][c]) continue;
            EXPECT_EQ(a.sections[r][c]->fibers, b.sections[r][c]->fibers);
            EXPECT_EQ(a.sections[r][c]->packing_fraction,
                      b.sections[r][c]->packing_fraction);
        }
    }
}

}  // namespace

TEST(Sim2dPart, RoundTripsTalliesAndParameters) {
    TempDir dir("sim2d_part");
    sim2d::Sim2dParams random;
    random.fibers = sim2d::FiberSource::Random;
    random.fiber_radii = {2, 3};
    random.configs = 3;
    random.rays = 2000;
    random.bins = 30;
    random.seed = 77;
    sim2d::Sim2dParams rough = random;
    rough.fiber_radii = {3};
    rough.theta_bins = 6;
    rough.roughness = 0.3;
    for (const auto& [p, label] : {std::pair{single_params(), std::string("single")},
                                   std::pair{random, std::string("random")},
                                   std::pair{rough, std::string("random")}}) {
        const sim2d::Sim2dTallies t = sim2d::trace_tallies(p, {2, 3});
        const Sim2dPart part = read_sim2d_part(
            dir.write("part.json", sim2d_part_to_json(p, label, t).dump()));
        expect_same(part.tallies, t);
        EXPECT_EQ(part.fibers_label, label);
        // The parameters read back write the same loom.sim2d/1 as the originals.
        const sim2d::Sim2dRun run = sim2d::simulate(p);
        EXPECT_EQ(sim2d_to_json(part.params, label, run).dump(),
                  sim2d_to_json(p, label, run).dump());
    }
}

TEST(Sim2dPart, PartsNoTraceCouldWriteAreErrorsNamingTheFile) {
    TempDir dir("sim2d_part");
    const sim2d::Sim2dParams p = single_params();
    const nlohmann::json good =
        sim2d_part_to_json(p, "single", sim2d::trace_tallies(p, {2, 2}));  // all the rays
    ASSERT_NO_THROW(read_sim2d_part(dir.write("good.json", good.dump())));
    auto expect_error = [&](const std::function<void(nlohmann::json&)>& edit,
                            const std::string& fragment) {
        nlohmann::json j = good;
        edit(j);
        const auto path = dir.write("bad.json", j.dump());
        try {
            read_sim2d_part(path);
            ADD_FAILURE() << "no error for " << j.dump().substr(0, 200);
        } catch (const Error& e) {
            EXPECT_NE(e.text().find("bad.json"), std::string::npos) << e.text();
            EXPECT_NE(e.text().find(fragment), std::string::npos) << e.text();
        }
    };
    expect_error([](auto& j) { j["schema"] = "loom.sim2d/1"; }, "schema");
    expect_error([](auto& j) { j["shard"] = "3/2"; }, "shard");
    expect_error([](auto& j) { j["shard"] = 2; }, "shard");
    expect_error([](auto& j) { j["params"]["bins"] = 1; }, "bins");
    expect_error([](auto& j) { j["params"].erase("seed"); }, "seed");
    expect_error([](auto& j) { j["settings"][0]["rays"] = -5; }, "rays");
    expect_error([](auto& j) { j["settings"][0]["rays"] = 1u << 30; }, "rays");
    expect_error([](auto& j) { j["settings"][0]["hist"][3] = -1; }, "hist");
    expect_error([](auto& j) { j["settings"][0]["hist"].erase(0); }, "hist");
    expect_error([](auto& j) { j["settings"][0]["hist"][3] = 1ull << 62; }, "energy");
    expect_error(
        [](auto& j) {
            auto& h = j["settings"][0]["hist"];
            for (std::size_t b = 0; b < h.size(); ++b)
                if (h[b].template get<std::uint64_t>() > 0) {
                    h[b] = h[b].template get<std::uint64_t>() - 1;
                    break;
                }
        },
        "lobes");
    expect_error([](auto& j) { j["sections"][0] = {nullptr, nullptr}; }, "packings");
    expect_error([](auto& j) { j["sections"][0][0] = {3, 1.5}; }, "packing");
    expect_error(
        [](auto& j) {
            j["settings"].push_back(j["settings"][0]);
            j["settings"].push_back(j["settings"][0]);
        },
        "settings");
}

}  // namespace loom::io
