#pragma once

#include <filesystem>
#include <optional>

#include <loom/sim2d/cross_section.h>

namespace loom::io {

/// \brief Reads a measured cross-section: one fiber per line as `x y r` (whitespace
/// separated, any length unit), blank lines and `#` comments ignored.
///
/// \param boundary_radius The thread radius R; if absent, the smallest circle about the
///        origin that encloses every fiber.
/// \return A validated cross-section. Throws Error naming the file and line for
///         unreadable files, malformed lines, and fibers that overlap or leave the
///         boundary.
sim2d::CrossSection read_circles_file(const std::filesystem::path& path,
                                      std::optional<double> boundary_radius);

}  // namespace loom::io
