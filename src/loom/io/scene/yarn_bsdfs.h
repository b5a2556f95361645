#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <string_view>

#include <loom/fiber/chiang.h>
#include <loom/render/material.h>

namespace loom::io {

// A yarns file: a Mitsuba 3 scene XML that defines the fiber bsdfs `warp` and `weft`
// (scenes/fabric_yarns.xml, a synthetic capture's truth_yarns.xml), which
// scenes/fabric_cylinder.xml includes (-D yarns=FILE) and `loom predict
// --reference-yarns` reads.

/// \brief The fiber materials of the bsdfs with the ids `warp` and `weft` of the yarns
/// file \p path (relative filenames in it resolve against its folder). Throws Error for a
/// file parse_scene_file rejects, a missing id, a bsdf that cannot be built and one that
/// is not a fiber model (hair or thread).
std::array<render::Material, 2> read_yarn_bsdfs(const std::filesystem::path& path);

/// \brief A yarns file whose `warp` and `weft` are Chiang fibers (bsdf `hair`) of \p
/// fiber, headed by the XML comment \p comment.
std::string yarn_bsdfs_xml(const fiber::ChiangParams<Float, 3>& fiber,
                           std::string_view comment);

/// \brief A yarns file whose `warp` and `weft` are the thread BCSDF (bsdf `thread`) of
/// the loom.thread/1 file \p thread_file (as written: relative to the yarns file's
/// folder), headed by the XML comment \p comment.
std::string yarn_bsdfs_xml(const std::string& thread_file, std::string_view comment);

}  // namespace loom::io
