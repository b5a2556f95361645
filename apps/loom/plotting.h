#pragma once

#include <string>

namespace loom::app {

/// \brief Runs scripts/plot/<script> from the source tree with Debian's python3 (which
/// has python3-matplotlib) and \p arguments (already quoted). Throws Error naming \p flag
/// if the script fails.
void run_plot_script(const std::string& script, const std::string& arguments,
                     const std::string& flag);

/// '\p text' quoted for the shell.
std::string shell_quote(const std::string& text);

}  // namespace loom::app
