#pragma once

namespace loom {

/// How much Loom writes to standard error.
enum class Verbosity { Quiet, Normal, Verbose };

/// \brief Configures spdlog's default logger (standard error, "loom: " prefix) and
/// whether progress bars are drawn. Call once at program start; library code logs with
/// spdlog::info etc. and never configures sinks itself.
///
/// Quiet shows warnings and errors only and disables progress bars.
void init_logging(Verbosity verbosity);

}  // namespace loom
