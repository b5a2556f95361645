#pragma once

#include <filesystem>
#include <map>
#include <string>

#include <loom/io/scene/scene_xml.h>
#include <loom/render/scene.h>

namespace loom::io {

/// \brief Builds the renderer's in-memory scene from a parsed Mitsuba 3 XML scene (the
/// subset of docs/scenes.md): the path integrator, one perspective sensor with its film
/// and sampler, shapes with their bsdfs and area emitters, and lights, with Mitsuba 3's
/// defaults. Geometry files (OBJ, PLY, Mitsuba curve text, .hair, loom.patch/1) and the
/// files bsdfs and emitters name (loom.thread/1, EXR) are read, and geometry is
/// transformed to world space, here. Every object built is checked with
/// SceneObject::check_all_used(), so an unsupported property or child is an Error.
///
/// Throws Error naming the scene's file:line for an unsupported plugin type, property or
/// child, a missing file, a bad value (including a fiber model's parameter out of range)
/// and a scene without a sensor; a reader's Error for a malformed data file names that
/// file.
render::Scene build_scene(const SceneObject& root);

/// parse_scene_file(\p path, \p defines) then build_scene().
render::Scene load_scene(const std::filesystem::path& path,
                         const SceneDefines& defines = {});

}  // namespace loom::io
