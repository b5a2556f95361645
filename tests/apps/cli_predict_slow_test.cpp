// loom predict end to end (slow label: full inversions).

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <loom/io/formats/image_file.h>
#include <loom/io/schemas/fit_json.h>

#include "support/cli_run.h"

TEST(PredictCli, InvertsWeavesAndRendersTheDefaultCapture) {
    const auto dir = std::filesystem::temp_directory_path()
                     / ("loom_cli_predict_" + std::to_string(::getpid()));
    const auto r =
        loom::test::run_loom("predict --out " + dir.string() + " --spp 64 --res 64 -q");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const loom::render::Image img = loom::io::read_image(dir / "cloth.exr");
    EXPECT_EQ(img.width, 64);
    double mean = 0;
    for (const auto& p : img.pixels) mean += (p[0] + p[1] + p[2]) / 3;
    EXPECT_GT(mean / double(img.pixels.size()), 0.01);  // the cloth is lit
    EXPECT_NO_THROW(loom::io::read_thread_file(dir / "thread.json"));
    EXPECT_TRUE(std::filesystem::exists(dir / "patch.json"));
    // The round trip on views the inversion did not see: the inverted thread looks like
    // the one the photos were rendered from (issue 9's target: within 2 %).
    const nlohmann::json report =
        nlohmann::json::parse(std::ifstream(dir / "report.json"));
    EXPECT_EQ(report["inversion"]["relative_rms_error_per_photo"].size(), 6u);
    const nlohmann::json& held_out =
        report["held_out"]["appearance_difference_from_truth"];
    ASSERT_EQ(held_out.size(), 2u);
    for (const auto& [view, difference] : held_out.items())
        EXPECT_LT(difference.get<double>(), 0.02) << view;
    // The cloth woven from the true thread (scenes/capture/truth_yarns.xml) looks like
    // the predicted one: the same mean colour within 3 %, and block differences no
    // larger than the two renders' noise makes them.
    const nlohmann::json& reference = report["reference"];
    EXPECT_GT(reference["blocks"].get<int>(), 100);
    for (const auto& ratio : reference["mean_colour_ratio"])
        EXPECT_NEAR(ratio.get<double>(), 1, 0.03);
    EXPECT_LT(reference["block_relative_rms"].get<double>(),
              1.2 * reference["block_relative_rms_from_noise"].get<double>());
    EXPECT_EQ(loom::io::read_image(dir / "cloth_compare.png").width, 3 * 64);
    std::filesystem::remove_all(dir);
}

// A synthetic capture of Chiang fibers (--synthesize --chiang), then a prediction from it
// as from a user's capture. Whichever model the inversion keeps (a single Chiang fiber
// for the 2-ply thread, or the thread BCSDF), it must hold on views the inversion did not
// see about as well as on those it fitted, and its cloth must look like the cloth of the
// Chiang plies themselves (truth_yarns.xml). The cloth is the open one of 10 threads per
// cm, half as thick as their spacing: on fixed seeds this run keeps the Chiang fiber
// (held out 12.5 % and 16.6 %, fitted at most 17.4 %) and gives mean colour
// ratios (0.84, 0.98, 1.12) at a noise of about 85 % on blocks of one pixel (2 spp). The
// default closed cloth (30 per cm, 0.9 of the spacing), whose yarns light each other
// more, amplifies the model's error to ratios of 0.46 to 0.56.
TEST(PredictCli, SynthesizesAChiangCaptureAndPredictsFromIt) {
    const auto dir = std::filesystem::temp_directory_path()
                     / ("loom_cli_chiang_" + std::to_string(::getpid()));
    auto r = loom::test::run_loom("predict --synthesize " + (dir / "capture").string()
                                  + " --chiang --photo-size 32 -q");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "capture" / "truth.json"));
    r = loom::test::run_loom("predict " + (dir / "capture" / "capture.json").string()
                             + " --pattern twill:2/1 --out " + (dir / "out").string()
                             + " --spp 2 --res 16 --density 10 --thickness 0.5 -q");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(loom::io::read_image(dir / "out" / "sheets" / "front_sheet.png").width,
              3 * 32);
    const nlohmann::json report =
        nlohmann::json::parse(std::ifstream(dir / "out" / "report.json"));
    double worst_fitted = 0;
    for (const auto& [view, error] :
         report["inversion"]["relative_rms_error_per_photo"].items()) {
        EXPECT_LT(error.get<double>(), 0.3) << view;
        worst_fitted = std::max(worst_fitted, error.get<double>());
    }
    const nlohmann::json& held_out = report["held_out"]["relative_rms_error_per_photo"];
    ASSERT_EQ(held_out.size(), 2u);
    for (const auto& [view, error] : held_out.items())
        EXPECT_LT(error.get<double>(), 1.5 * worst_fitted) << view;
    // The cloth of the capture's truth_yarns.xml (Chiang plies), rendered beside.
    const nlohmann::json& reference = report["reference"];
    EXPECT_EQ(loom::io::read_image(dir / "out" / "cloth_reference.exr").width, 16);
    EXPECT_GT(reference["blocks"].get<int>(), 100);
    for (const auto& ratio : reference["mean_colour_ratio"])
        EXPECT_NEAR(ratio.get<double>(), 1, 0.4);
    EXPECT_LT(reference["block_relative_rms"].get<double>(),
              1.5 * reference["block_relative_rms_from_noise"].get<double>());
    std::filesystem::remove_all(dir);
}
