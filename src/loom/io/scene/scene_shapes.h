#pragma once

// Internal to loom_io: the scene builders for shapes (triangle meshes, spheres, curves).
// Not part of the module's interface.

#include <array>

#include <loom/io/scene/scene_xml.h>
#include <loom/render/scene.h>
#include <loom/render/shape_data.h>

namespace loom::io::plugins {

using render::CurveSet;
using render::TriangleMesh;
using Geometry = decltype(render::Shape::geometry);

/// \brief Loom's `patch`: every ply as a uniform B-spline, the patch repeated tiles_x x
/// tiles_y times by its lattice vectors, then mapped by to_world. Index 0 holds the
/// warp plies, 1 the weft plies.
std::array<CurveSet, 2> patch_shape(const SceneObject& s);

/// Appends the strands of \p b to \p a.
void append_curves(CurveSet& a, const CurveSet& b);

/// The geometry of every shape type but `patch`.
Geometry build_geometry(const SceneObject& s);

}  // namespace loom::io::plugins
