#pragma once

#include <filesystem>

#include <loom/render/shape_data.h>

namespace loom::io {

/// \brief Reads a triangle mesh from a Wavefront OBJ (`.obj`) or PLY (`.ply`) file,
/// chosen by the extension (in any letter case).
///
/// **OBJ**: `v x y z [w]` (`w`, or the `r g b` of the vertex-colour extension, is
/// ignored), `vt u [v [w]]` (v defaults to 0), `vn x y z`, and `f` whose corners are `v`,
/// `v/vt`, `v//vn` or `v/vt/vn`: 1-based, or negative to count back from the last one
/// read so far. Each distinct (v, vt, vn) triple becomes one mesh vertex, so uvs and
/// normals are per vertex. Comments (`#` to the end of the line) and the `g o s usemtl
/// mtllib l p mg` statements are ignored; any other statement is an error.
///
/// **PLY** (1.0: ascii, binary_little_endian, binary_big_endian): `element vertex` with
/// `x y z`, optionally `nx ny nz` and one uv pair `u v`, `s t`, `texture_u texture_v` or
/// `texture_s texture_t`; `element face` with a list `vertex_indices` (or
/// `vertex_index`). An ascii element takes one line. Other elements and properties are
/// read and skipped.
///
/// In both, a polygon becomes a fan of triangles around its first corner, values are
/// kept as stored (no axis swap, no uv flip, normals not renormalised) and the mesh has
/// uvs (normals) on every vertex or on none.
///
/// \return positions, normals and uvs (each empty or one per position) and at least one
/// triangle.
///
/// Throws Error naming file:line (text) or the file (binary PLY) for: a malformed or
/// out-of-range number, a NaN or infinite value, an index that is 0 or out of range, a
/// face with fewer than 3 corners, faces that disagree on having uvs or normals, an
/// unknown statement or PLY property type, a PLY header that promises more data than the
/// file holds, a truncated file, no faces, and an extension other than .obj or .ply.
render::TriangleMesh read_mesh_file(const std::filesystem::path& path);

}  // namespace loom::io
