#pragma once

#include <CLI/CLI.hpp>

namespace loom::app {

/// \brief The whole `loom` command line on \p app: the global options (--threads,
/// --quiet, --verbose, applied once the line is parsed) and every subcommand. What the
/// executable parses and the Python module runs, so both take the same flags, defaults
/// and checks.
void add_command_line(CLI::App& app);

}  // namespace loom::app
