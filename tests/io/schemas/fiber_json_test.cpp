// loom.thread/1 files of either inverted model (io/schemas/fiber_json.h).

#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/io/schemas/fiber_json.h>
#include <loom/io/schemas/fit_json.h>

#include "support/temp_dir.h"

namespace loom::io {
namespace {

using ChiangP = fiber::ChiangParams<double, 3>;
using ThreadP = fiber::ThreadParams<double, 3>;
using test::TempDir;

ChiangP chiang() {
    ChiangP c;
    c.eta = 1.52;
    c.sigma_a = Spectrum<double, 3>(0.31, 0.72, 1.43);
    c.beta_m = 0.27;
    c.beta_n = 0.41;
    c.alpha = 2.5;
    return c;
}

/// The message of the Error \p f throws ("" if none).
template <typename F>
std::string error_of(F&& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

TEST(FiberJson, BothModelsReadBackToTheirParameters) {
    TempDir dir("fiber_json_round_trip");
    const auto chiang_file =
        dir.write("c.json", fiber_to_json(chiang(), {{"n", 1}}).dump());
    const inverse::FiberParams c = read_fiber_file(chiang_file);
    ASSERT_TRUE(std::holds_alternative<ChiangP>(c));
    const ChiangP& got = std::get<ChiangP>(c);
    EXPECT_EQ(got.eta, 1.52);
    EXPECT_EQ(fiber::pack(got), fiber::pack(chiang()));

    ThreadP t;
    t.sigma_a = Spectrum<double, 3>(0.1, 0.2, 0.3);
    const auto thread_file = dir.write("t.json", fiber_to_json(t, {}).dump());
    const inverse::FiberParams read = read_fiber_file(thread_file);
    ASSERT_TRUE(std::holds_alternative<ThreadP>(read));
    EXPECT_EQ(fiber::pack(std::get<fiber::ThreadParams<double, 3>>(read)),
              fiber::pack(t));
}

TEST(FiberJson, ATiltOfZeroMayBeLeftOut) {
    TempDir dir("fiber_json_tilt");
    const auto file =
        dir.write("c.json",
                  R"({"schema": "loom.thread/1", "model": "chiang", "eta": 1.55,
            "sigma_a": [0.1, 0.2, 0.3], "beta_m": 0.3, "beta_n": 0.4})");
    EXPECT_EQ(std::get<ChiangP>(read_fiber_file(file)).alpha, 0.0);
}

TEST(FiberJson, BadFilesNameTheFileAndTheProblem) {
    TempDir dir("fiber_json_bad");
    const auto other = dir.write(
        "m.json", R"({"schema": "loom.thread/1", "model": "zhu", "eta": 1.55})");
    EXPECT_NE(error_of([&] { read_fiber_file(other); }).find("model 'zhu'"),
              std::string::npos);
    const auto rough =
        dir.write("r.json",
                  R"({"schema": "loom.thread/1", "model": "chiang", "eta": 1.55,
            "sigma_a": [0.1, 0.2, 0.3], "beta_m": 1.5, "beta_n": 0.4})");
    const std::string e = error_of([&] { read_fiber_file(rough); });
    EXPECT_NE(e.find("beta_m"), std::string::npos) << e;
    EXPECT_NE(e.find("r.json"), std::string::npos) << e;
    const auto short_sigma =
        dir.write("s.json",
                  R"({"schema": "loom.thread/1", "model": "chiang", "eta": 1.55,
            "sigma_a": [0.1, 0.2], "beta_m": 0.3, "beta_n": 0.4})");
    EXPECT_NE(error_of([&] { read_fiber_file(short_sigma); }).find("3 numbers"),
              std::string::npos);
}

}  // namespace
}  // namespace loom::io
