// loom invert and loom predict on the shipped synthetic capture: outputs and errors.

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <loom/io/formats/image_file.h>
#include <loom/io/schemas/fiber_json.h>
#include <loom/io/schemas/fit_json.h>

#include "support/cli_run.h"

namespace {

using loom::test::CliRun;
using loom::test::expect_one_line_error;
using loom::test::run_loom;

const std::string k_capture =
    std::string(LOOM_SOURCE_DIR) + "/scenes/capture/capture.json";

class InvertCli : public testing::Test {
protected:
    void SetUp() override {
        dir = std::filesystem::temp_directory_path()
              / ("loom_cli_invert_" + std::to_string(::getpid()));
        std::filesystem::create_directories(dir);
    }
    void TearDown() override { std::filesystem::remove_all(dir); }
    std::filesystem::path dir;
};

TEST_F(InvertCli, WritesAValidThreadFileWithItsLoss) {
    // --out in a directory that does not exist yet: it is made before the inversion.
    const std::string out = (dir / "results" / "thread.json").string();
    const auto r =
        run_loom("invert " + k_capture + " --model thread --iterations 8 --refinements 2 -q "
                 "--out " + out + " --sheets " + (dir / "sheets").string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // One photo | render | difference sheet per photo, three photos wide.
    const loom::render::Image sheet =
        loom::io::read_image(dir / "sheets" / "front_sheet.png");
    EXPECT_EQ(sheet.width, 3 * 128);
    EXPECT_EQ(sheet.height, 128);
    const loom::fiber::ThreadParams<double, 3> t = loom::io::read_thread_file(out);
    std::ifstream in(out);
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    EXPECT_NE(text.find("\"loss\""), std::string::npos);
    EXPECT_GT(t.scale.lambda[0], 0);
}

// --model chiang writes a loom.thread/1 file of model "chiang" with the inversion's
// report; --heldout validates on the views it names, and with -q the summary line on
// stderr still gives each one's error.
TEST_F(InvertCli, InvertsAChiangFiberAndReportsHeldOutViews) {
    const std::string out = (dir / "fiber.json").string();
    const auto r = run_loom("invert " + k_capture
                            + " --model chiang --iterations 4 --refinements 1 -q --out "
                            + out + " --heldout " + std::string(LOOM_SOURCE_DIR)
                            + "/scenes/capture/heldout.json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("loom invert: chiang model, loss "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("held out: side-oblique "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(", back-oblique "), std::string::npos) << r.err;
    const loom::inverse::FiberParams fiber = loom::io::read_fiber_file(out);
    using Chiang = loom::fiber::ChiangParams<double, 3>;
    ASSERT_TRUE(std::holds_alternative<Chiang>(fiber));
    const nlohmann::json doc = nlohmann::json::parse(std::ifstream(out));
    EXPECT_EQ(doc["model"], "chiang");
    const nlohmann::json& fit = doc["source"]["inversion"]["fits"][0];
    EXPECT_EQ(fit["standard_errors"].size(), 6u);
    EXPECT_EQ(fit["validation"]["kind"], "heldout");
    EXPECT_EQ(fit["validation"]["relative_rms_per_view"].size(), 2u);
}

TEST_F(InvertCli, BadCapturesGiveOneLine) {
    std::ofstream(dir / "bad.json") << R"({"schema": "loom.capture/1", "photos": []})";
    expect_one_line_error(run_loom("invert " + (dir / "bad.json").string() + " -q"),
                          "bad.json");
    expect_one_line_error(run_loom("invert /no/such/capture.json -q"),
                          "/no/such/capture.json");
    expect_one_line_error(run_loom("invert " + k_capture + " --iterations -3 -q"),
                          "iterations");
    expect_one_line_error(run_loom("invert " + k_capture + " --refinements 5000 -q"),
                          "refinements");
    expect_one_line_error(run_loom("invert " + k_capture + " --model hair -q"),
                          "--model");
    expect_one_line_error(run_loom("invert " + k_capture + " --eta 0.5 -q"), "--eta");
    expect_one_line_error(
        run_loom("invert " + k_capture + " --heldout /no/such/heldout.json -q"),
        "/no/such/heldout.json");
    std::ofstream(dir / "file") << "";  // --out under a file: refused before inverting
    const CliRun under_file = run_loom("invert " + k_capture + " -q --out "
                                       + (dir / "file" / "t.json").string());
    expect_one_line_error(under_file, "cannot make the directory: Not a directory");
    expect_one_line_error(under_file, "(" + (dir / "file").string() + ")");
}

// The reference yarns of `loom predict` are checked before the (minutes long) inversion.
TEST_F(InvertCli, PredictRefusesBadReferenceYarnsBeforeInverting) {
    expect_one_line_error(
        run_loom("predict --reference-yarns /no/such/yarns.xml -q --out "
                 + (dir / "p").string()),
        "--reference-yarns");
    std::ofstream(dir / "warp_only.xml")
        << R"(<scene version="3.0.0"><bsdf type="hair" id="warp"/></scene>)";
    expect_one_line_error(
        run_loom("predict --reference-yarns " + (dir / "warp_only.xml").string()
                 + " -q --out " + (dir / "p").string()),
        "weft");
    EXPECT_FALSE(std::filesystem::exists(dir / "p" / "thread.json"));
}

// So are the cloth's density and thread thickness.
TEST_F(InvertCli, PredictRefusesABadClothBeforeInverting) {
    const std::string out = " -q --out " + (dir / "p").string();
    expect_one_line_error(run_loom("predict --density 0" + out), "--density");
    expect_one_line_error(run_loom("predict --density 30,2000" + out), "--density");
    expect_one_line_error(run_loom("predict --thickness 3" + out), "--thickness");
    EXPECT_FALSE(std::filesystem::exists(dir / "p" / "thread.json"));
}

}  // namespace
