#pragma once

// Shared by the libFuzzer targets of fuzz/: each one feeds the input bytes to one reader
// of loom::io and treats a loom::Error as the expected outcome for bad input. Anything
// else that leaves the reader (another exception, a crash, a leak, a sanitizer report)
// is a finding.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include <loom/core/error.h>

namespace loom::fuzz {

/// \brief This process's scratch directory (under the system's temporary directory),
/// created on first use and removed at exit. It holds the input file and the assets.
const std::filesystem::path& scratch_dir();

/// \brief Copies fuzz/assets/ (small meshes, curves, a patch, a thread, scene includes)
/// into scratch_dir() and writes the small images that capture seeds name
/// (`<photo>.exr` for the photo names of scenes/capture, `mask.png`, `photo.pfm`,
/// `photo.png`), once per process. Files that the inputs name resolve there.
void install_assets();

/// \brief Writes the input to scratch_dir() / \p name, replacing what the last input
/// left, and returns that path: for readers that take only a path.
std::filesystem::path write_input(const std::uint8_t* data, std::size_t size,
                                  std::string_view name);

/// \brief The input as text (for readers with an in-memory entry point).
inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
    return {reinterpret_cast<const char*>(data), size};
}

/// \brief Prints \p e on stderr when the environment sets LOOM_FUZZ_VERBOSE (to see
/// why a seed is rejected: `LOOM_FUZZ_VERBOSE=1 build-fuzz/fuzz/fuzz_obj FILE`).
void note_error(const Error& e);

/// \brief Runs \p read, swallowing loom::Error only; returns 0 for
/// LLVMFuzzerTestOneInput.
template <typename F>
int expect_errors(F&& read) {
    try {
        read();
    } catch (const Error& e) {
        note_error(e);  // the promised outcome for malformed input
    }
    return 0;
}

}  // namespace loom::fuzz
