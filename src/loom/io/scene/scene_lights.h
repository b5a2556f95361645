#pragma once

// Internal to loom_io: the scene builder for top-level emitters (lights). Not part of
// the module's interface.

#include <loom/io/scene/scene_xml.h>
#include <loom/render/light.h>

namespace loom::io::plugins {

/// A top-level emitter: constant, envmap, point or directional.
render::Light build_light(const SceneObject& e);

}  // namespace loom::io::plugins
