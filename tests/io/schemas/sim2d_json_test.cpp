#include <cmath>

#include <gtest/gtest.h>

#include <loom/io/schemas/sim2d_json.h>

namespace loom::io {

TEST(Sim2dJson, HoldsTheSchemaParamsAndEveryResult) {
    sim2d::Sim2dParams p;
    p.fibers = sim2d::FiberSource::Single;
    p.rays = 2000;
    p.bins = 36;
    p.sigma_a = {0, 0.1};
    p.theta_i_deg = {0, 20};
    sim2d::Sim2dRun run = sim2d::simulate(p);
    // Through text and back, as a reader of the file sees it.
    auto j = nlohmann::json::parse(sim2d_to_json(p, "single", run).dump());
    EXPECT_EQ(j["schema"], "loom.sim2d/1");
    EXPECT_EQ(j["bins"], 36);
    EXPECT_EQ(j["complete"], true);
    EXPECT_EQ(j["params"]["fibers"], "single");
    EXPECT_EQ(j["params"]["rays"], 2000);
    EXPECT_EQ(j["params"]["configs"], 1);
    EXPECT_EQ(j["params"]["sigma_a"].size(), 2u);
    ASSERT_EQ(j["results"].size(), 4u);
    const auto& r = j["results"][3];
    EXPECT_TRUE(r["fiber_radius"].is_null());
    EXPECT_EQ(r["theta_i_deg"], 20.0);
    EXPECT_EQ(r["sigma_a"], 0.1);
    ASSERT_EQ(r["intensity"].size(), 36u);
    for (const char* lobe : {"R", "TT", "TRT", "higher"})
        EXPECT_EQ(r["lobes"][lobe].size(), 36u);
    double energy = 0;
    for (double v : r["intensity"]) energy += v * 2 * 3.14159265358979 / 36;
    EXPECT_NEAR(energy + r["absorbed"].get<double>() + r["lost"].get<double>()
                    + r["unscattered"].get<double>(),
                1, 1e-9);
}

}  // namespace loom::io
