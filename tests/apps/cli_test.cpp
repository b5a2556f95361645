// The loom executable as a user meets it: exit codes, the one-line error, JSON output.

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/stat.h>
#include <sys/wait.h>

#include "support/cli_run.h"

namespace {

using loom::test::CliRun;
using loom::test::expect_one_line_error;

CliRun run(const std::string& args) {
    return loom::test::run_loom(args);
}

/// The subcommands main.cpp registers, in the order `loom --help` lists them.
const std::vector<std::string> k_subcommands = {"fit",     "furnace", "invert", "merge",
                                                "predict", "render",  "serve",  "sim2d",
                                                "sim3d",   "weave"};

/// The name and the description of each line of the "Subcommands:" section of \p help,
/// in order.
std::vector<std::pair<std::string, std::string>> listed_subcommands(
    const std::string& help) {
    std::vector<std::pair<std::string, std::string>> listed;
    std::istringstream in(
        help.substr(std::min(help.find("\nSubcommands:\n"), help.size())));
    std::string line;
    std::getline(in, line);  // the empty line before the heading
    std::getline(in, line);  // the heading
    while (std::getline(in, line) && !line.empty()) {
        std::istringstream words(line);
        std::string name, description;
        words >> name >> std::ws;
        std::getline(words, description);
        listed.emplace_back(name, description);
    }
    return listed;
}

/// The whole of \p path.
std::string file_text(const std::filesystem::path& path) {
    std::ifstream in(path);
    return {std::istreambuf_iterator<char>(in), {}};
}

}  // namespace

TEST(Cli, HelpListsTheSubcommands) {
    const CliRun r = run("--help");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out.rfind("Loom predicts how a woven fabric looks", 0), 0u) << r.out;
    const auto listed = listed_subcommands(r.out);
    std::vector<std::string> names;
    for (const auto& entry : listed) names.push_back(entry.first);
    EXPECT_EQ(names, k_subcommands) << r.out;

    // Each one's own help opens with the description the list gives it, then its usage;
    // and README.md or docs/ documents it as `loom <name>`.
    std::string docs = file_text(std::filesystem::path(LOOM_SOURCE_DIR) / "README.md");
    for (const auto& entry : std::filesystem::directory_iterator(
             std::filesystem::path(LOOM_SOURCE_DIR) / "docs"))
        if (entry.path().extension() == ".md") docs += file_text(entry.path());
    for (const auto& [name, description] : listed) {
        EXPECT_GT(description.size(), 20u) << name << ": " << description;
        const CliRun own = run(name + " --help");
        ASSERT_EQ(own.exit_code, 0) << name << ": " << own.err;
        EXPECT_EQ(own.out.rfind(description + "\nUsage: loom " + name + " [OPTIONS]", 0),
                  0u)
            << own.out;
        EXPECT_NE(docs.find("`loom " + name + "`"), std::string::npos) << name;
    }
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

TEST(Cli, Sim3dWritesThetaAndPhiAndIsReproducibleAcrossThreads) {
    std::string args =
        "sim3d --fibers random --fiber-radius 2 --configs 2 --rays 3000 --roughness 0.2 "
        "--theta-bins 18 --theta-i 30 --sigma-a 0 --bins 36 --seed 4 -q";
    CliRun one = run(args + " --threads 1"), two = run(args + " --threads 2");
    ASSERT_EQ(one.exit_code, 0) << one.err;
    EXPECT_EQ(one.out, two.out);
    auto j = nlohmann::json::parse(one.out);
    EXPECT_EQ(j["schema"], "loom.sim3d/1");
    EXPECT_EQ(j["theta_bins"], 18);
    EXPECT_EQ(j["params"]["roughness"], 0.2);
    ASSERT_EQ(j["results"][0]["intensity"].size(), 18u);
    EXPECT_EQ(j["results"][0]["intensity"][0].size(), 36u);
    // Energy: what was tallied plus what missed every fiber is every ray (sigma_a = 0).
    double tallied = 0;
    for (const auto& row : j["results"][0]["intensity"])
        for (double v : row)
            tallied += v * (3.14159265358979 / 18) * (2 * 3.14159265358979 / 36);
    EXPECT_NEAR(tallied + j["results"][0]["unscattered"].get<double>()
                    + j["results"][0]["lost"].get<double>(),
                1, 1e-6);
}

TEST(Cli, Sim3dBadFlagsGiveOneLineAndExitCode2) {
    expect_one_line_error(run("sim3d --roughness 2"), "roughness");
    expect_one_line_error(run("sim3d --roughness nan"), "roughness");
    expect_one_line_error(run("sim3d --theta-bins 0"), "theta");
    expect_one_line_error(run("sim3d --theta-bins 1000000"), "theta");
    expect_one_line_error(run("sim2d --roughness 0.1"), "--roughness");
}

TEST(Cli, WeaveWritesAPatchMitsubaCurvesAndAnObj) {
    const auto dir = std::filesystem::temp_directory_path()
                     / ("loom_cli_weave_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::string json = (dir / "p.json").string(), curves = (dir / "p.txt").string(),
                      obj = (dir / "p.obj").string();
    CliRun r = run("weave --pattern plain --ends 4 --picks 4 --plies 3 --out " + json
                   + " --curves " + curves + " --obj " + obj + " -q");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::ifstream in(json);
    auto j = nlohmann::json::parse(in);
    EXPECT_EQ(j["schema"], "loom.patch/1");
    EXPECT_EQ(j["yarns"].size(), 8u);
    EXPECT_TRUE(j["relaxation"]["converged"].get<bool>());
    EXPECT_GE(j["params"]["min_clearance"].get<double>(), 0.99);
    EXPECT_EQ(j["yarns"][0]["plies"].size(), 3u);
    // Mitsuba's bsplinecurve text: 4 numbers per line, a blank line after each of the
    // 8 x 3 curves, each with the fit's control points.
    std::ifstream text(curves);
    int curves_seen = 0, points = 0;
    for (std::string line; std::getline(text, line);) {
        if (line.empty()) {
            EXPECT_EQ(points, int(j["yarns"][0]["plies"][0]["control_points"].size()));
            ++curves_seen;
            points = 0;
            continue;
        }
        std::istringstream fields(line);
        double v[4];
        for (double& x : v) EXPECT_TRUE(bool(fields >> x)) << line;
        ++points;
    }
    EXPECT_EQ(curves_seen, 24);
    std::ifstream mesh(obj);
    std::string all((std::istreambuf_iterator<char>(mesh)), {});
    EXPECT_NE(all.find("\nf "), std::string::npos);
    std::filesystem::remove_all(dir);
}

// --density weaves at a sett: the patch's lattice is its threads at 10 / density mm, and
// the params say so with the cover factor (the built-ins' threads are half their
// spacing: about 0.75 for plain).
TEST(Cli, WeaveAtADensityReportsItAndItsCover) {
    const auto dir = std::filesystem::temp_directory_path()
                     / ("loom_cli_density_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::string json = (dir / "p.json").string();
    CliRun r = run("weave --pattern twill:2/1 --density 40,25 --out " + json);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("40 ends x 25 picks per cm; cover factor"), std::string::npos)
        << r.err;
    const auto j = nlohmann::json::parse(std::ifstream(json));
    EXPECT_DOUBLE_EQ(j["lattice"]["a"][0].get<double>(), 3 * 0.25);
    EXPECT_DOUBLE_EQ(j["lattice"]["b"][1].get<double>(), 3 * 0.4);
    EXPECT_DOUBLE_EQ(j["params"]["density_per_cm"][0].get<double>(), 40);
    EXPECT_DOUBLE_EQ(j["params"]["density_per_cm"][1].get<double>(), 25);
    EXPECT_NEAR(j["params"]["cover_factor"].get<double>(), 0.75, 0.03);
    EXPECT_TRUE(j["relaxation"]["converged"].get<bool>());
    std::filesystem::remove_all(dir);
}

TEST(Cli, WeaveBadInputGivesOneLineAndExitCode2) {
    expect_one_line_error(run("weave --pattern twill:2"), "twill");
    expect_one_line_error(run("weave --pattern /no/such/draft.wif"),
                          "/no/such/draft.wif");
    expect_one_line_error(run("weave --pattern plain --contraction 0.1"), "contraction");
    expect_one_line_error(run("weave --pattern plain --ends 100000"), "512");
    expect_one_line_error(run("weave --pattern plain --plies 0"), "plies");
    expect_one_line_error(run("weave --pattern plain --density 0"), "--density");
    expect_one_line_error(run("weave --pattern plain --density 30,nan"), "--density");
    expect_one_line_error(run("weave --pattern plain --density 30,20,10"), "--density");
    expect_one_line_error(run("weave --pattern plain --density 5000"), "1000");
    expect_one_line_error(run("weave --pattern plain --thickness 2"), "--thickness");
    expect_one_line_error(run("weave --pattern plain --thickness nan"), "--thickness");
    const auto wif = std::filesystem::temp_directory_path()
                     / ("loom_cli_bad_" + std::to_string(::getpid()) + ".wif");
    std::ofstream(wif) << "[WIF]\nVersion=1.1\n[THREADING]\n1=1\nthis line is broken\n";
    expect_one_line_error(run("weave --pattern " + wif.string()), wif.string() + ":5");
    std::filesystem::remove(wif);
}

namespace {

/// Runs `loom ARGS` (shell redirections allowed), sends it Ctrl-C (SIGINT) after
/// \p seconds, and returns its exit status.
int exit_status_after_ctrl_c(const std::string& args, int seconds) {
    const std::string cmd = "sh -c '" + std::string(LOOM_EXE) + " " + args
                            + " & p=$!; sleep " + std::to_string(seconds)
                            + "; kill -INT $p; wait $p; echo $?'";
    FILE* pipe = ::popen(cmd.c_str(), "r");
    char buf[64] = {};
    const std::size_t n = std::fread(buf, 1, sizeof buf - 1, pipe);
    ::pclose(pipe);
    return std::atoi(std::string(buf, n).c_str());
}

}  // namespace

TEST(Cli, Sim2dCtrlCWritesWhatFinishedAndExits130) {
    auto path = std::filesystem::temp_directory_path()
                / ("loom_cli_int_" + std::to_string(::getpid()) + ".json");
    // A run far too long to finish, interrupted after two seconds: few packings (built
    // in a moment, even on a loaded machine) of very many rays each.
    EXPECT_EQ(
        exit_status_after_ctrl_c(
            "sim2d --fibers random --fiber-radius 0.5 --configs 20 --rays 100000000 "
            "-q --out "
                + path.string(),
            2),
        130);
    std::ifstream in(path);
    ASSERT_TRUE(in) << "no output written";
    auto j = nlohmann::json::parse(in);
    EXPECT_EQ(j["complete"], false);
    ASSERT_EQ(j["results"].size(), 1u);
    EXPECT_GT(j["results"][0]["rays"].get<long long>(), 0);
    std::filesystem::remove(path);
}

// A relaxation far too long to finish (a dense 52 x 38, 8-shaft draft: 90 flattened
// yarns, 31,616 nodes), interrupted after three seconds: it said where it was every two
// seconds, wrote the patch relaxed so far with its plies, marked not converged, and
// exits 130.
TEST(Cli, WeaveCtrlCWritesThePatchSoFarAndExits130) {
    const auto base = std::filesystem::temp_directory_path()
                      / ("loom_cli_weave_int_" + std::to_string(::getpid()));
    const std::string out = base.string() + ".json", log = base.string() + ".log";
    const std::string draft =
        std::string(LOOM_SOURCE_DIR) + "/bench/drafts/shafts8_52x38.wif";
    EXPECT_EQ(exit_status_after_ctrl_c(
                  "weave --pattern " + draft + " --out " + out + " 2> " + log, 3),
              130);
    std::ifstream in(out);
    ASSERT_TRUE(in) << "no patch written";
    const auto j = nlohmann::json::parse(in);
    EXPECT_EQ(j["relaxation"]["converged"], false);
    EXPECT_GT(j["relaxation"]["iterations"].get<int>(), 0);
    EXPECT_LT(j["relaxation"]["energy"].get<double>(),
              j["relaxation"]["initial_energy"].get<double>());
    EXPECT_EQ(j["yarns"].size(), 90u);
    std::stringstream text;
    text << std::ifstream(log).rdbuf();
    EXPECT_NE(text.str().find("relax: iteration"), std::string::npos) << text.str();
    EXPECT_NE(text.str().find("interrupted"), std::string::npos) << text.str();
    std::filesystem::remove(out);
    std::filesystem::remove(log);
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

/// A fresh scratch directory for one test, removed at its end.
struct ScratchDir {
    std::filesystem::path path =
        std::filesystem::temp_directory_path()
        / ("loom_cli_"
           + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name())
           + "_" + std::to_string(::getpid()));
    ScratchDir() { std::filesystem::create_directories(path); }
    ~ScratchDir() { std::filesystem::remove_all(path); }
    std::string operator/(const std::string& name) const {
        return (path / name).string();
    }
};

TEST(Cli, AnUnwritablePlotIsOneLineNamingItBeforeAnyWork) {
    // /proc takes no new files: found before the simulation, not after it.
    CliRun r = run("sim2d --fibers single --rays 100000000 --plot /proc/x.png");
    expect_one_line_error(r, "cannot write the plot: No such file or directory");
    expect_one_line_error(r, "(/proc/x.png)");
    const ScratchDir dir;
    r = run("weave --pattern plain --plot " + dir.path.string());
    expect_one_line_error(r, "cannot write the plot: it is a directory");
    EXPECT_EQ(r.err.find("matplotlib"), std::string::npos) << r.err;
}

TEST(Cli, APlotScriptsFailureIsItsOwnErrorInOneLine) {
    // A matplotlib that is missing, then one that fails otherwise, for the plot script.
    const ScratchDir dir;
    std::filesystem::create_directories(dir.path / "matplotlib");
    const auto fake = [&](const std::string& init) {
        std::ofstream(dir / "matplotlib/__init__.py") << init << "\n";
    };
    const char* old = std::getenv("PYTHONPATH");
    const std::string saved = old ? old : "";
    ::setenv("PYTHONPATH", dir.path.c_str(), 1);
    fake("raise ImportError('No module named matplotlib', name='matplotlib')");
    CliRun missing = run("sim2d --rays 100 -q --plot " + (dir / "a.png"));
    fake("raise RuntimeError('no display of that kind')");
    CliRun broken = run("sim2d --rays 100 -q --plot " + (dir / "a.png"));
    if (old)
        ::setenv("PYTHONPATH", saved.c_str(), 1);
    else
        ::unsetenv("PYTHONPATH");
    expect_one_line_error(missing, "Python module matplotlib is not available");
    expect_one_line_error(missing, dir / "a.png");
    expect_one_line_error(broken, "RuntimeError: no display of that kind");
    EXPECT_EQ(broken.err.find("matplotlib"), std::string::npos) << broken.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "a.png"));
}

TEST(Cli, SeedsCountsAndSizesOutOfRangeAreErrorsNotWrappedOrIgnored) {
    for (const char* seed : {"-1", "99999999999999999999", "1e3", "0x10"}) {
        const std::string s = std::string(" --seed ") + seed;
        expect_one_line_error(run("sim2d --rays 10" + s), "a seed is an integer");
        expect_one_line_error(run("furnace --samples 10" + s), "a seed is an integer");
        expect_one_line_error(run("render scene.xml" + s), "a seed is an integer");
        expect_one_line_error(run("invert capture.json" + s), "a seed is an integer");
        expect_one_line_error(run("fit --target t.json" + s), "a seed is an integer");
    }
    expect_one_line_error(run("weave --pattern plain --ends -1"), "--ends");
    expect_one_line_error(run("weave --pattern plain --picks 0"), "--picks");
    expect_one_line_error(run("render scene.xml --spp 0"), "--spp");
    expect_one_line_error(run("furnace --samples -1"), "--samples");
    expect_one_line_error(run("sim2d --rays 99999999999999999999"), "--rays");
    expect_one_line_error(run("sim2d --thread-radius inf"), "--thread-radius");
    expect_one_line_error(run("sim2d --fiber-radius nan"), "--fiber-radius");
    expect_one_line_error(run("weave --pattern plain --flatness nan"), "--flatness");
    expect_one_line_error(run("predict --synthesize x --spp 0"), "--spp");
    EXPECT_FALSE(std::filesystem::exists("x"));
}

TEST(Cli, OutMustBeARegularFileOrANewName) {
    const ScratchDir dir;
    // A pipe stands for a device node such as /dev/full.
    ASSERT_EQ(::mkfifo((dir / "pipe").c_str(), 0644), 0);
    CliRun r = run("furnace --samples 10 --out " + (dir / "pipe"));
    expect_one_line_error(r, "not a regular file");
    expect_one_line_error(r, dir / "pipe");
    EXPECT_TRUE(std::filesystem::is_fifo(dir / "pipe"));
    expect_one_line_error(run("furnace --samples 10 --out " + dir.path.string()),
                          "it is a directory");
    expect_one_line_error(run("sim2d --rays 10 --out " + (dir / "pipe")),
                          "not a regular file");
    expect_one_line_error(run("render " + std::string(LOOM_SOURCE_DIR)
                              + "/scenes/hairball.xml --out /proc/x.exr"),
                          "/proc/x.exr");
    expect_one_line_error(run("invert " + std::string(LOOM_SOURCE_DIR)
                              + "/scenes/capture/capture.json --sheets /proc/x"),
                          "cannot make the directory");
}

TEST(Cli, AFailedFurnaceReportExitsNonZero) {
    // Too few samples for the uniform estimator to meet pbrt's bound of 0.05.
    CliRun r = run("furnace --sweep --samples 300");
    EXPECT_NE(r.out.find("White furnace (sigma_a = 0): FAIL"), std::string::npos)
        << r.out;
    expect_one_line_error(r, "the white furnace test failed");
    r = run("furnace --sweep --samples 20000 --sigma-a 0.5");  // no PASS/FAIL line
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out.find("FAIL"), std::string::npos) << r.out;
}

// loom fit, on a small random-packing target made once by loom sim2d.
class CliFit : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        dir() = std::filesystem::temp_directory_path()
                / ("loom_cli_fit_" + std::to_string(::getpid()));
        std::filesystem::remove_all(dir());
        std::filesystem::create_directories(dir());
        CliRun r =
            run("sim2d --fibers random --fiber-radius 2 --configs 2 --rays 20000 "
                "--sigma-a 0,0.1 --theta-i 0,30 --bins 72 -q --out "
                + path("T.json"));
        ASSERT_EQ(r.exit_code, 0) << r.err;
    }
    static void TearDownTestSuite() { std::filesystem::remove_all(dir()); }

    static std::filesystem::path& dir() {
        static std::filesystem::path d;
        return d;
    }
    static std::string path(const std::string& name) { return (dir() / name).string(); }
    static nlohmann::ordered_json read_json(const std::string& name) {
        std::ifstream in(path(name));
        EXPECT_TRUE(in) << "no " << name;
        return in ? nlohmann::ordered_json::parse(in) : nlohmann::ordered_json();
    }
    static bool exists(const std::string& name) {
        return std::filesystem::exists(dir() / name);
    }
    /// `loom fit` on the target, plus \p args.
    static CliRun bare_fit(const std::string& args) {
        return run("fit --target " + path("T.json") + " -q " + args);
    }
    /// `loom fit` on the target with the quick settings, plus \p args.
    static CliRun fit(const std::string& args) {
        return bare_fit("--iterations 300 --heights 100 --restarts 2 " + args);
    }
};

TEST_F(CliFit, OneFitWritesTheFitAndTheDefaultThreadFile) {
    CliRun r = fit("--sigma-a 0 --theta-i 0 --out " + path("F.json"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out, "");  // the JSON went to --out
    auto j = read_json("F.json");
    EXPECT_EQ(j["schema"], "loom.fit/1");
    EXPECT_EQ(j["model"], "thread");
    EXPECT_EQ(j["mode"], "per-angle");
    EXPECT_EQ(j["target"], path("T.json"));
    EXPECT_EQ(j["complete"], true);
    EXPECT_EQ(j["options"]["heights"], 100);
    EXPECT_EQ(j["options"]["max_iterations"], 300);
    EXPECT_EQ(j["options"]["restarts"], 2);
    ASSERT_EQ(j["fits"].size(), 1u);
    const auto& f = j["fits"][0];
    EXPECT_EQ(f["fiber_radius"], 2.0);
    EXPECT_EQ(f["sigma_a"], 0.0);
    ASSERT_EQ(f["angles"].size(), 1u);
    EXPECT_EQ(f["angles"][0]["theta_i_deg"], 0.0);
    EXPECT_EQ(f["angles"][0]["curve"].size(), 72u);
    EXPECT_LE(f["iterations"].get<int>(), 300);
    EXPECT_TRUE(f["parameters"].contains("lambda_1"));

    // OUT's stem + .thread.json: the fitted thread, with the fit's values.
    auto t = read_json("F.thread.json");
    EXPECT_EQ(t["schema"], "loom.thread/1");
    EXPECT_EQ(t["scale"]["form"], "constant");
    EXPECT_EQ(t["scale"]["lambda"][1], f["parameters"]["lambda_1"]);
    EXPECT_EQ(t["beta"][2], f["parameters"]["beta_2"]);
    EXPECT_EQ(t["sigma_a"][0], f["parameters"]["sigma_a"]);
    EXPECT_EQ(t["source"]["fit"], path("F.json"));
    EXPECT_EQ(t["source"]["target"], path("T.json"));

    // --thread-out puts it elsewhere; without --out the fit goes to stdout.
    r = fit("--sigma-a 0.1 --theta-i 30 --thread-out " + path("custom.json"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    auto out = nlohmann::json::parse(r.out);
    EXPECT_EQ(out["schema"], "loom.fit/1");
    ASSERT_EQ(out["fits"].size(), 1u);
    EXPECT_EQ(out["fits"][0]["sigma_a"], 0.1);
    EXPECT_EQ(read_json("custom.json")["schema"], "loom.thread/1");
}

TEST_F(CliFit, JointFitsBothAnglesWithOneParameterVector) {
    CliRun r = fit("--sigma-a 0 --joint --out " + path("J.json"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    auto j = read_json("J.json");
    EXPECT_EQ(j["mode"], "joint");
    ASSERT_EQ(j["fits"].size(), 1u);
    const auto& f = j["fits"][0];
    ASSERT_EQ(f["angles"].size(), 2u);
    EXPECT_EQ(f["angles"][0]["theta_i_deg"], 0.0);
    EXPECT_EQ(f["angles"][1]["theta_i_deg"], 30.0);
    EXPECT_TRUE(f["parameters"].contains("r2b"));  // lambda_p from eq. 5
    EXPECT_FALSE(f["parameters"].contains("lambda_0"));
    auto t = read_json("J.thread.json");
    EXPECT_EQ(t["scale"]["form"], "eq5");
    EXPECT_EQ(t["source"]["mode"], "joint");
}

TEST_F(CliFit, ZhuModelsWriteNoThreadFile) {
    for (std::string model : {"zhu", "zhu-improved"}) {
        SCOPED_TRACE(model);
        const std::string name = "Z-" + model;
        CliRun r = fit("--sigma-a 0.1 --theta-i 30 --model " + model + " --out "
                       + path(name + ".json"));
        ASSERT_EQ(r.exit_code, 0) << r.err;
        auto j = read_json(name + ".json");
        EXPECT_EQ(j["schema"], "loom.fit/1");
        EXPECT_EQ(j["model"], model);
        ASSERT_EQ(j["fits"].size(), 1u);
        EXPECT_TRUE(j["fits"][0]["parameters"].contains("beta"));
        EXPECT_FALSE(exists(name + ".thread.json"));
    }
}

TEST_F(CliFit, BadInputsGiveOneLineAndExitCode2) {
    expect_one_line_error(run("fit --target " + path("none.json")), path("none.json"));
    {
        std::ofstream(path("text.json")) << "not json\n";
        CliRun r = run("fit --target " + path("text.json"));
        expect_one_line_error(r, "not valid JSON");
        expect_one_line_error(r, path("text.json"));
    }
    expect_one_line_error(fit("--model marschner"), "marschner");
    expect_one_line_error(fit("--sigma-a 7"), "no result of the target matches");
    expect_one_line_error(fit("--thread-out " + path("X.json")), "--thread-out");
    EXPECT_FALSE(exists("X.json"));
    expect_one_line_error(
        fit("--model zhu --sigma-a 0 --theta-i 0 --thread-out " + path("X.json")),
        "--thread-out");
    // Out of range: caught before any fit runs, with nothing written.
    expect_one_line_error(bare_fit("--restarts 0 --out " + path("E.json")),
                          "restarts = 0");
    expect_one_line_error(bare_fit("--iterations 0 --out " + path("E.json")),
                          "iterations = 0");
    expect_one_line_error(bare_fit("--heights 7 --out " + path("E.json")),
                          "7 offsets: need an even count");
    expect_one_line_error(fit("--sigma-a 0,x"), "--sigma-a");
    expect_one_line_error(fit("--sigma-a inf"), "'inf' is not a finite number");
    expect_one_line_error(fit("--theta-i 0,nan"), "--theta-i");
    expect_one_line_error(bare_fit("--restarts many"), "--restarts");
    expect_one_line_error(run("fit --sigma-a 0"), "command line");  // no --target
    EXPECT_FALSE(exists("E.json"));  // nothing written on error
}

TEST_F(CliFit, SameResultsAtAnyThreadCount) {
    // Every target, per angle: 4 fits, 8 restarts spread over the threads.
    const std::string args = "--seed 5 --out ";
    CliRun one = fit(args + path("D1.json") + " --threads 1"),
           two = fit(args + path("D2.json") + " --threads 2");
    ASSERT_EQ(one.exit_code, 0) << one.err;
    ASSERT_EQ(two.exit_code, 0) << two.err;
    auto a = read_json("D1.json"), b = read_json("D2.json");
    ASSERT_EQ(a["fits"].size(), 4u);
    // Wall times differ; nothing else may.
    std::function<void(nlohmann::ordered_json&)> drop_seconds =
        [&](nlohmann::ordered_json& j) {
            if (j.is_object()) j.erase("seconds");
            if (j.is_structured())
                for (auto& child : j) drop_seconds(child);
        };
    EXPECT_TRUE(a["fits"][0].contains("seconds"));
    drop_seconds(a);
    drop_seconds(b);
    EXPECT_FALSE(a.contains("seconds"));
    EXPECT_FALSE(a["fits"][0].contains("seconds"));
    EXPECT_EQ(a["fits"], b["fits"]);
    EXPECT_EQ(a, b);
    EXPECT_FALSE(exists("D1.thread.json"));  // several fits: no default thread file
}
