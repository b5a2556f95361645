#pragma once

// loom.thread/1 files of either inverted model: the thread BCSDF ("model": "thread",
// fit_json.h) or one Chiang fiber ("model": "chiang").

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include <loom/inverse/invert.h>

namespace loom::io {

/// \brief The `loom.thread/1` document of \p params: thread_to_json's for a thread; for
/// a Chiang fiber {"schema", "model": "chiang", eta, sigma_a, beta_m, beta_n, tilt_deg,
/// source}. \p source records where it came from (free-form object).
nlohmann::ordered_json fiber_to_json(const inverse::FiberParams& params,
                                     const nlohmann::ordered_json& source);

/// \brief Reads a `loom.thread/1` file of either model (a file without "model" is a
/// thread), validating it as its BCSDF does. Throws Error naming the file for malformed
/// JSON, another schema or model, missing fields or values out of range.
inverse::FiberParams read_fiber_file(const std::filesystem::path& path);

/// read_fiber_file's reading of a parsed document (its schema not checked), errors
/// naming \p where.
inverse::FiberParams fiber_from_json(const nlohmann::json& doc, const std::string& where);

}  // namespace loom::io
