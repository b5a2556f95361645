#pragma once

#include <filesystem>
#include <string_view>

namespace loom {

/// \brief Writes \p contents to \p path atomically: a temporary file beside it is
/// written, flushed to disk and renamed over \p path, so readers (and an interrupted run)
/// only ever see the old file or the complete new one.
///
/// Throws Error naming the path if any step fails; the temporary file is removed then.
void write_file_atomic(const std::filesystem::path& path, std::string_view contents);

}  // namespace loom
