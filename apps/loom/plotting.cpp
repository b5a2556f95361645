#include "plotting.h"

#include <cstdlib>
#include <fstream>
#include <system_error>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>

#include <loom/core/atomic_file.h>
#include <loom/core/error.h>

namespace loom::app {

namespace {

/// \brief The error of a plot script that exited with \p status, from its standard
/// error \p log: its `plot: error: ...` line, else its last line (a Python traceback
/// ends with the exception).
std::string script_failure(const std::string& script, int status,
                           const std::filesystem::path& log) {
    std::ifstream in(log);
    std::string error, last;
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("plot: error: ", 0) == 0) error = line.substr(13);
        if (line.find_first_not_of(" \t") != std::string::npos) last = line;
    }
    if (!error.empty()) return error;
    if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
        return "python3 is not installed (scripts/setup.sh installs it)";
    if (!last.empty()) return fmt::format("{} failed: {}", script, last);
    return WIFEXITED(status)
               ? fmt::format("{} exited with code {}", script, WEXITSTATUS(status))
               : fmt::format("{} was stopped by a signal", script);
}

}  // namespace

void check_plot_file(const std::filesystem::path& png) {
    check_output_file(png, "the plot");
}

std::string shell_quote(const std::string& text) {
    std::string quoted = "'";
    for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return quoted + "'";
}

void run_plot_script(const std::string& script, const std::string& arguments,
                     const std::filesystem::path& png) {
    check_plot_file(png);
    const std::string path = std::string(LOOM_SOURCE_DIR) + "/scripts/plot/" + script;
    const char* python =
        ::access("/usr/bin/python3", X_OK) == 0 ? "/usr/bin/python3" : "python3";
    const std::filesystem::path log =
        std::filesystem::temp_directory_path()
        / fmt::format("loom-plot-{}-{}.log", ::getpid(), script);
    const std::string cmd = fmt::format("{} {} {}", python, shell_quote(path), arguments);
    spdlog::info("plotting: {}", cmd);
    const int status =
        std::system(fmt::format("{} 2>{}", cmd, shell_quote(log.string())).c_str());
    {
        std::ifstream in(log);
        for (std::string line; std::getline(in, line);)
            if (line.rfind("plot: warning: ", 0) == 0)
                spdlog::warn("{}", line.substr(15));
    }
    const bool failed = status != 0;
    const std::string why = failed ? script_failure(script, status, log) : std::string();
    std::error_code ignored;
    std::filesystem::remove(log, ignored);
    require(!failed, "cannot write the plot: " + why, png.string());
}

}  // namespace loom::app
