#pragma once

// Internal to loom_io: the scene builder for bsdfs (materials). Not part of the
// module's interface.

#include <string_view>

#include <loom/io/scene/scene_xml.h>
#include <loom/render/material.h>

namespace loom::io::plugins {

/// \brief An index of refraction given as a number or by name (any letter case), as
/// Mitsuba's int_ior / ext_ior; \p fallback names the default.
double ior(const SceneObject& bsdf, std::string_view name, std::string_view fallback);

/// Every bsdf type but `twosided` (which SceneBuilder unwraps).
render::Material build_bsdf(const SceneObject& bsdf);

/// True for the fiber models, which only curve shapes can carry.
bool is_fiber(const render::Material& m);

}  // namespace loom::io::plugins
