// loom sim2d / sim3d --shard and loom merge as a cluster user drives them: the shards
// run by GNU parallel (scripts/setup.sh installs it) merge into the unsharded run's
// bytes, and a wrong set of parts is one error line with exit code 2.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "support/cli_run.h"
#include "support/temp_dir.h"

namespace {

using loom::test::CliRun;
using loom::test::expect_one_line_error;
using loom::test::run_loom;

std::string file_text(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

/// The flags of a small sweep: two fiber radii, two theta_i, two sigma_a.
std::string sweep_flags(int seed = 21) {
    return "--fibers random --fiber-radius 1,2.5 --configs 6 --rays 20000 "
           "--sigma-a 0,0.1 --theta-i 0,30 --bins 72 -q --seed "
           + std::to_string(seed);
}
std::string sweep(int seed = 21) {
    return "sim2d " + sweep_flags(seed);
}

}  // namespace

TEST(CliShards, ThreeShardsUnderGnuParallelMergeIntoTheUnshardedBytes) {
    ASSERT_EQ(std::system("parallel --version >/dev/null 2>&1"), 0)
        << "GNU parallel is missing: scripts/setup.sh --deps installs it";
    loom::test::TempDir dir("cli_shards");
    const std::string d = dir.path().string();
    ASSERT_EQ(run_loom(sweep() + " --out " + d + "/whole.json").exit_code, 0);
    // The recipe of docs/cluster.md.
    const std::string recipe = "parallel --halt now,fail=1 " + std::string(LOOM_EXE) + " "
                               + sweep() + " --threads 1 --shard {}/3 --out " + d
                               + "/part{}.json ::: 1 2 3";
    ASSERT_EQ(std::system(recipe.c_str()), 0) << recipe;
    const CliRun merged =
        run_loom("merge " + d + "/part3.json " + d + "/part1.json " + d + "/part2.json");
    ASSERT_EQ(merged.exit_code, 0) << merged.err;
    EXPECT_EQ(merged.out, file_text(dir.path() / "whole.json"));  // byte for byte
}

// scripts/slurm/sim2d_array.sh as Slurm runs it (the task's variables set, no Slurm
// needed): an array numbered from 5, so the shards are 1..3 whatever its first index.
TEST(CliShards, TheSlurmArrayScriptsTasksMergeIntoTheUnshardedBytes) {
    loom::test::TempDir dir("cli_shards_slurm");
    const std::string d = dir.path().string();
    const CliRun whole = run_loom(sweep());
    ASSERT_EQ(whole.exit_code, 0) << whole.err;
    for (int task = 5; task <= 7; ++task) {
        const std::string cmd =
            "SLURM_ARRAY_TASK_ID=" + std::to_string(task)
            + " SLURM_ARRAY_TASK_MIN=5 SLURM_ARRAY_TASK_COUNT=3 SLURM_CPUS_PER_TASK=2 LOOM="
            + std::string(LOOM_EXE) + " " + std::string(LOOM_SOURCE_DIR)
            + "/scripts/slurm/sim2d_array.sh " + d + "/parts " + sweep_flags();
        ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    }
    const CliRun merged =
        run_loom("merge " + d + "/parts/part-1-of-3.json " + d
                 + "/parts/part-2-of-3.json " + d + "/parts/part-3-of-3.json");
    ASSERT_EQ(merged.exit_code, 0) << merged.err;
    EXPECT_EQ(merged.out, whole.out);
}

TEST(CliShards, Sim3dShardsMergeIntoTheUnshardedBytes) {
    loom::test::TempDir dir("cli_shards3d");
    const std::string d = dir.path().string();
    const std::string run3d =
        "sim3d --fibers random --fiber-radius 3 --configs 2 --rays 4000 --roughness 0.2 "
        "--theta-bins 9 --bins 36 --seed 2 -q";
    const CliRun whole = run_loom(run3d);
    ASSERT_EQ(whole.exit_code, 0) << whole.err;
    for (const char* k : {"1", "2"})
        ASSERT_EQ(run_loom(run3d + " --shard " + k + "/2 --out " + d + "/p" + k + ".json")
                      .exit_code,
                  0);
    const CliRun merged = run_loom("merge " + d + "/p1.json " + d + "/p2.json");
    ASSERT_EQ(merged.exit_code, 0) << merged.err;
    EXPECT_EQ(merged.out, whole.out);
}

TEST(CliShards, AWrongSetOfPartsIsOneErrorLine) {
    loom::test::TempDir dir("cli_shards_bad");
    const std::string d = dir.path().string();
    for (const char* k : {"1", "2", "3"})
        ASSERT_EQ(run_loom(sweep() + " --shard " + std::string(k) + "/3 --out " + d + "/p"
                           + k + ".json")
                      .exit_code,
                  0);
    ASSERT_EQ(run_loom(sweep(22) + " --shard 3/3 --out " + d + "/other.json").exit_code,
              0);
    expect_one_line_error(run_loom("merge " + d + "/p1.json " + d + "/p2.json"),
                          "shard 3/3 is missing");
    expect_one_line_error(run_loom("merge " + d + "/p1.json " + d + "/p2.json " + d
                                   + "/p2.json " + d + "/p3.json"),
                          "given twice");
    expect_one_line_error(
        run_loom("merge " + d + "/p1.json " + d + "/p2.json " + d + "/other.json"),
        "'seed' differs");
    expect_one_line_error(run_loom("merge " + d + "/p1.json " + d + "/nothing.json"),
                          "nothing.json");
    expect_one_line_error(run_loom(sweep() + " --shard 4/3"), "shard 4/3");
    expect_one_line_error(run_loom(sweep() + " --shard 1-3"), "K/N");
    expect_one_line_error(run_loom(sweep() + " --shard 1/3 --plot " + d + "/x.png"),
                          "--plot");
}
