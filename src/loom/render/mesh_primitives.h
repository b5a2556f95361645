#pragma once

#include <Eigen/Core>

#include <loom/render/shape_data.h>

namespace loom::render {

// Mitsuba's tessellated primitives as plain meshes, and the map of a mesh to world space
// (what io's `rectangle` and `cylinder` shapes are, and what a scene built as values
// uses for the same shapes).

/// Segments around and rings along the tessellated cylinder (unit_tube).
constexpr int k_tube_sides = 256, k_tube_rings = 4;

/// \brief Mitsuba's `rectangle`: the square [-1, 1]^2 at z = 0, normal +z, uv in [0,
/// 1]^2, two triangles.
TriangleMesh unit_rectangle();

/// \brief The open unit tube x^2 + y^2 = 1, z in [0, 1] (k_tube_sides x k_tube_rings
/// quads), with outward normals and uv = (angle / 2 pi, z); the seam's vertices are
/// doubled so that u runs 0 to 1.
TriangleMesh unit_tube();

/// \brief Mitsuba's `cylinder` frame: the map of unit_tube to the open tube of \p radius
/// from \p p0 to \p p1 (translate(p0) * to_frame(Frame(d)) * scale(r, r, |d|), d = p1 -
/// p0, the frame Duff et al.'s basis around d). \p p0 and \p p1 must differ.
Eigen::Matrix4d cylinder_frame(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                               double radius);

/// \brief Maps \p mesh by the affine \p m (column vectors): positions as points, normals
/// by the inverse transpose of its linear part (renormalised). \p m must be invertible.
void transform_mesh(const Eigen::Matrix4d& m, TriangleMesh& mesh);

}  // namespace loom::render
