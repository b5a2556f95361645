// The loom executable as a user meets it: exit codes, the one-line error, JSON output.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

namespace {

struct CliRun {
    int exit_code;
    std::string out, err;
};

CliRun run(const std::string& args) {
    std::filesystem::path err_file = std::filesystem::temp_directory_path()
                                     / ("loom_cli_err_" + std::to_string(::getpid()));
    std::string cmd = std::string(LOOM_EXE) + " " + args + " 2>" + err_file.string();
    FILE* pipe = ::popen(cmd.c_str(), "r");
    CliRun r{-1, {}, {}};
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;)
        r.out.append(buf, n);
    int status = ::pclose(pipe);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::ifstream in(err_file);
    r.err.assign(std::istreambuf_iterator<char>(in), {});
    std::filesystem::remove(err_file);
    return r;
}

void expect_one_line_error(const CliRun& r, const std::string& fragment) {
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.err.rfind("loom: error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
}

}  // namespace

TEST(Cli, HelpListsTheSubcommands) {
    CliRun r = run("--help");
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_NE(r.out.find("furnace"), std::string::npos) << r.out;
}

TEST(Cli, FurnacePrintsOneJsonObjectWithAlbedoAndStderr) {
    CliRun r =
        run("furnace --beta-m 0.4 --beta-n 0.6 --sigma-a 0,0,0 --theta-o 30 "
            "--samples 50000 --seed 3");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    auto j = nlohmann::json::parse(r.out);
    ASSERT_EQ(j["albedo"].size(), 3u);
    ASSERT_EQ(j["stderr"].size(), 3u);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(j["albedo"][c].get<double>(), 1.0, 1e-4);
    EXPECT_EQ(j["schema"], "loom.furnace/1");
    EXPECT_EQ(j["params"]["beta_n"].get<double>(), 0.6);
}

TEST(Cli, FurnaceWithAbsorptionIsBelowOneAndReproducible) {
    std::string args = "furnace --sigma-a 0.5,1,2 --samples 40000 --seed 9 --threads 1";
    CliRun a = run(args),
           b = run("furnace --sigma-a 0.5,1,2 --samples 40000 --seed 9 --threads 2");
    ASSERT_EQ(a.exit_code, 0) << a.err;
    auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
    EXPECT_EQ(ja["albedo"], jb["albedo"]);  // same seed, any thread count
    EXPECT_LT(ja["albedo"][2].get<double>(), ja["albedo"][0].get<double>());
    EXPECT_LT(ja["albedo"][0].get<double>(), 1.0);
}

TEST(Cli, OutOfRangeParametersGiveOneLineAndExitCode2) {
    expect_one_line_error(run("furnace --beta-m 1.5"), "beta_m");
    expect_one_line_error(run("furnace --beta-n nan"), "beta_n");
    expect_one_line_error(run("furnace --eta 0.9"), "eta");
    expect_one_line_error(run("furnace --theta-o 95"), "theta_o");
    expect_one_line_error(run("furnace --sigma-a 1,2"), "--sigma-a");
    expect_one_line_error(run("furnace --sigma-a 0,-1,0"), "sigma_a");
    expect_one_line_error(run("furnace --samples 0"), "sample count");
    expect_one_line_error(run("furnace --color 0,0.5,0.5"), "colour");
    expect_one_line_error(run("furnace --samples many"), "--samples");
    expect_one_line_error(run("furnace --model marschner"), "--model");
    expect_one_line_error(run("furnace --out /no/such/dir/x.json --samples 10"),
                          "/no/such/dir");
    expect_one_line_error(run("nosuchcommand"), "command line");
}

TEST(Cli, Sim2dWritesTheSchemaAndIsReproducibleAcrossThreads) {
    std::string args =
        "sim2d --fibers random --fiber-radius 2 --configs 2 --rays 3000 "
        "--sigma-a 0,0.1 --bins 36 --seed 4 -q";
    CliRun one = run(args + " --threads 1"), two = run(args + " --threads 2");
    ASSERT_EQ(one.exit_code, 0) << one.err;
    EXPECT_EQ(one.out, two.out);  // byte for byte
    auto j = nlohmann::json::parse(one.out);
    EXPECT_EQ(j["schema"], "loom.sim2d/1");
    EXPECT_EQ(j["results"].size(), 2u);
    EXPECT_EQ(j["results"][0]["fiber_radius"], 2.0);
}

TEST(Cli, Sim2dBadFlagsGiveOneLineAndExitCode2) {
    expect_one_line_error(run("sim2d --fibers random --fiber-radius 10"), "fiber radius");
    expect_one_line_error(run("sim2d --fibers random --fiber-radius 12,1"),
                          "fiber radius");
    expect_one_line_error(run("sim2d --sigma-a 0,-1"), "sigma_a");
    expect_one_line_error(run("sim2d --rays 0"), "rays");
    expect_one_line_error(run("sim2d --theta-i 90"), "theta_i");
    expect_one_line_error(run("sim2d --sigma-a 0,,1"), "--sigma-a");
    expect_one_line_error(run("sim2d --fibers /no/such/circles.txt"),
                          "/no/such/circles.txt");
    expect_one_line_error(run("sim2d --bins 0"), "bins");
}

TEST(Cli, Sim2dCtrlCWritesWhatFinishedAndExits130) {
    auto path = std::filesystem::temp_directory_path()
                / ("loom_cli_int_" + std::to_string(::getpid()) + ".json");
    // A run far too long to finish, interrupted after two seconds.
    std::string cmd =
        "sh -c '" + std::string(LOOM_EXE)
        + " sim2d --fibers random --fiber-radius 0.5 --configs 500 -q --out "
        + path.string() + " & p=$!; sleep 2; kill -INT $p; wait $p; echo $?'";
    FILE* pipe = ::popen(cmd.c_str(), "r");
    char buf[64] = {};
    std::size_t n = std::fread(buf, 1, sizeof buf - 1, pipe);
    ::pclose(pipe);
    EXPECT_EQ(std::string(buf, n), "130\n");
    std::ifstream in(path);
    ASSERT_TRUE(in) << "no output written";
    auto j = nlohmann::json::parse(in);
    EXPECT_EQ(j["complete"], false);
    ASSERT_EQ(j["results"].size(), 1u);
    EXPECT_GT(j["results"][0]["rays"].get<long long>(), 0);
    std::filesystem::remove(path);
}

TEST(Cli, OutWritesTheJsonFile) {
    auto path = std::filesystem::temp_directory_path()
                / ("loom_cli_out_" + std::to_string(::getpid()) + ".json");
    CliRun r = run("furnace --samples 1000 --out " + path.string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::ifstream in(path);
    auto j = nlohmann::json::parse(in);
    EXPECT_EQ(j["samples"], 1000);
    std::filesystem::remove(path);
}
