#pragma once

#include <filesystem>
#include <string>

namespace loom::app {

/// \brief Checks that a plot can be written to \p png (a regular file or a new name in a
/// writable directory), before the work whose plot it is. Throws Error `cannot write the
/// plot: <reason> (<png>)`.
void check_plot_file(const std::filesystem::path& png);

/// \brief Runs scripts/plot/<script> from the source tree with Debian's python3 (which
/// has python3-matplotlib) and \p arguments (already quoted), to draw \p png.
///
/// Checks \p png first (check_plot_file). The script's warnings (`plot: warning: ...`)
/// become Loom's; if it fails, throws one Error naming \p png with the script's own error
/// line (a missing matplotlib among them), or the last line of its output.
void run_plot_script(const std::string& script, const std::string& arguments,
                     const std::filesystem::path& png);

/// '\p text' quoted for the shell.
std::string shell_quote(const std::string& text);

}  // namespace loom::app
