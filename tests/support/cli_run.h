#pragma once

// Runs the loom executable (LOOM_EXE, set by CMake) as a user would, for the CLI tests.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

namespace loom::test {

struct CliRun {
    int exit_code;
    std::string out, err;
};

/// `loom ARGS`, capturing standard output and standard error.
inline CliRun run_loom(const std::string& args) {
    const std::filesystem::path err_file =
        std::filesystem::temp_directory_path()
        / ("loom_cli_err_" + std::to_string(::getpid()));
    const std::string cmd =
        std::string(LOOM_EXE) + " " + args + " 2>" + err_file.string();
    FILE* pipe = ::popen(cmd.c_str(), "r");
    CliRun r{-1, {}, {}};
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;)
        r.out.append(buf, n);
    const int status = ::pclose(pipe);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::ifstream in(err_file);
    r.err.assign(std::istreambuf_iterator<char>(in), {});
    std::filesystem::remove(err_file);
    return r;
}

/// Loom's contract for bad input: exit code 2 and one line `loom: error: ...` naming it.
inline void expect_one_line_error(const CliRun& r, const std::string& fragment) {
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.err.rfind("loom: error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
}

}  // namespace loom::test
