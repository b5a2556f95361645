#pragma once

#include <CLI/CLI.hpp>

namespace loom::app {

/// Each subcommand registers its options on \p app and sets a callback that loads its
/// inputs, calls one library entry point and writes its outputs. A callback reports bad
/// input by throwing loom::Error.
void add_fit_command(CLI::App& app);
void add_furnace_command(CLI::App& app);
void add_invert_command(CLI::App& app);
void add_merge_command(CLI::App& app);
void add_predict_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_serve_command(CLI::App& app);
void add_sim2d_command(CLI::App& app);
void add_sim3d_command(CLI::App& app);
void add_weave_command(CLI::App& app);

}  // namespace loom::app
