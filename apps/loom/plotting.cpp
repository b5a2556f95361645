#include "plotting.h"

#include <cstdlib>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <loom/core/error.h>

namespace loom::app {

std::string shell_quote(const std::string& text) {
    std::string quoted = "'";
    for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return quoted + "'";
}

void run_plot_script(const std::string& script, const std::string& arguments,
                     const std::string& flag) {
    const std::string path = std::string(LOOM_SOURCE_DIR) + "/scripts/plot/" + script;
    const char* python =
        ::access("/usr/bin/python3", X_OK) == 0 ? "/usr/bin/python3" : "python3";
    std::string cmd = fmt::format("{} {} {}", python, shell_quote(path), arguments);
    spdlog::info("plotting: {}", cmd);
    require(std::system(cmd.c_str()) == 0,
            "plotting failed (it needs python3-matplotlib; scripts/setup.sh installs it)",
            flag);
}

}  // namespace loom::app
