#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <loom/fiber/thread.h>
#include <loom/fit/fitter.h>

namespace loom::io {

/// Where a fit's targets came from and how the run went.
struct FitRunInfo {
    std::string target;    ///< the sim2d file, as given
    double seconds = 0;    ///< wall time of the whole run
    bool complete = true;  ///< false after Ctrl-C
};

/// \brief The `loom.fit/1` document (docs/conventions.md): model, mode, options, and per
/// fit the target (fiber radius, sigma_a), named parameter values with bounds, and per
/// incidence angle the errors (relative L2, max abs) and the model curve.
nlohmann::ordered_json fit_to_json(const std::vector<fit::FitResult>& results,
                                   const std::vector<fit::TargetGroup>& groups,
                                   const fit::FitOptions& options,
                                   const FitRunInfo& info);

/// \brief The `loom.thread/1` document of a thread BCSDF: what rendering and inversion
/// read. \p source records where it came from (free-form object).
nlohmann::ordered_json thread_to_json(const fiber::ThreadParams<double, 3>& thread,
                                      const nlohmann::ordered_json& source);

/// \brief Reads a `loom.thread/1` file, validating it as ThreadBcsdf does; an absent
/// `tilt_deg` is 0 (files written before the tilt). Throws Error naming the file for
/// malformed JSON, a different schema, missing fields or values out of range.
fiber::ThreadParams<double, 3> read_thread_file(const std::filesystem::path& path);

/// read_thread_file's reading of a parsed document (its schema not checked), errors
/// naming \p where.
fiber::ThreadParams<double, 3> thread_from_json(const nlohmann::json& doc,
                                                const std::string& where);

}  // namespace loom::io
