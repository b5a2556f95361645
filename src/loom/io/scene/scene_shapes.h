#pragma once

// Internal to loom_io: the scene builders for shapes (triangle meshes, spheres, curves)
// and the loom.patch/1 reader shared with fabrics. Not part of the module's interface.

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <vector>

#include <loom/io/scene/scene_xml.h>
#include <loom/io/schemas/patch_json.h>
#include <loom/render/scene.h>
#include <loom/render/shape_data.h>

namespace loom::io::plugins {

using render::CurveSet;
using render::TriangleMesh;
using Geometry = decltype(render::Shape::geometry);

/// One ply of a loom.patch/1 file.
struct PatchPly {
    bool warp = true;
    double radius = 0;
    std::vector<std::array<double, 3>> control;
};

/// What the `patch` shape and the `fabric` bsdf read from a loom.patch/1 file.
struct PatchFile {
    Eigen::Vector3d a, b;  ///< lattice vectors
    std::vector<PatchPly> plies;
};

/// Reads the lattice and the plies of a loom.patch/1 file.
PatchFile read_patch_file(const std::filesystem::path& path);

/// \brief Loom's `patch`: every ply as a uniform B-spline, the patch repeated tiles_x x
/// tiles_y times by its lattice vectors, then mapped by to_world. Index 0 holds the
/// warp plies, 1 the weft plies.
std::array<CurveSet, 2> patch_shape(const SceneObject& s);

/// Appends the strands of \p b to \p a.
void append_curves(CurveSet& a, const CurveSet& b);

/// The geometry of every shape type but `patch`.
Geometry build_geometry(const SceneObject& s);

}  // namespace loom::io::plugins
