#pragma once

#include <filesystem>
#include <string_view>

namespace loom {

/// \brief Writes \p contents to \p path atomically: a temporary file beside it is
/// written, flushed to disk and renamed over \p path, so readers (and an interrupted run)
/// only ever see the old file or the complete new one.
///
/// \p path must be a regular file (or a link to one) or a new name: a directory, a device
/// (`/dev/full`), a pipe or a socket there is an error, never replaced by a file. Throws
/// Error naming the path if any step fails; the temporary file is removed then.
void write_file_atomic(const std::filesystem::path& path, std::string_view contents);

/// \brief Checks, before the work that makes an output, that write_file_atomic(\p path)
/// can succeed: \p path is a regular file or a new name, in an existing directory where
/// a file can be created (a probe file is made there and removed at once). Throws Error
/// `cannot write <what>: <reason>` naming the path ("the plot": `cannot write the plot:
/// it is a directory`, `cannot write the plot: No such file or directory`).
void check_output_file(const std::filesystem::path& path,
                       std::string_view what = "the file");

/// \brief Makes the output directory \p dir with its parents, if it is not one yet.
/// Throws Error `cannot make the directory: <reason>` naming \p dir when a file that is
/// not a directory is in the way or the file system refuses (`/proc/x`, a read-only
/// place), and when \p dir is a directory that Loom cannot create files in.
void make_output_directory(const std::filesystem::path& dir);

}  // namespace loom
