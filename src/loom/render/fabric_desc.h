#pragma once

#include <Eigen/Core>
#include <vector>

#include <loom/render/shape_data.h>
#include <loom/yarn/patch_plies.h>

namespace loom::render {

/// The largest crimp amplitude scale of a fabric (supplement Fig. 12's sweep).
constexpr double k_max_height_scale = 10;

/// \brief A woven fabric for two-scale rendering (supplement sec. 3, after Zhao et al.
/// [5]): one stored copy of a periodic yarn patch, instanced over a macro surface.
///
/// Patch space: x along the lattice vector a (the weft), y along b (the warp), z the
/// cloth normal, in the patch's own units (mm for `loom weave`). The patch tiles the
/// plane with a = (ax, 0, 0), b = (0, by, 0).
struct FabricDesc {
    CurveSet warp, weft;  ///< the plies of one period, periodic uniform B-splines
    float ax = 1, by = 1;
    int warp_material = 0, weft_material = 0;  ///< fiber materials (Scene::materials)
    /// The UV extent of one patch on the macro surface: patch space point (x, y) sits at
    /// (u, v) = (x / ax * patch_u, y / by * patch_v) (mod one patch).
    float patch_u = 1, patch_v = 1;
};

/// How a mesh's UVs map to lengths: the area-weighted mean of |dp/du| and |dp/dv| over
/// its triangles (scene units, mm for a fabric, per unit of u and of v).
struct UvScale {
    double u = 0, v = 0;
    /// The largest relative deviation of a triangle's |dp/du| or |dp/dv| from the mean
    /// (0 on a cylinder or rectangle; larger where the UVs stretch).
    double spread = 0;
};

/// \brief The UV scale of \p mesh (triangles whose UVs or positions are degenerate
/// skipped). Throws Error (where: "fabric") unless it has UVs, one per vertex, spanning
/// some area.
UvScale uv_scale(const TriangleMesh& mesh);

/// \brief The UV extent of one patch of \p fabric on a mesh of UV scale \p scale, at the
/// patch's own size: patch_u = ax / scale.u, patch_v = by / scale.v (both in mm).
void size_on(FabricDesc& fabric, const UvScale& scale);

/// One ply of a patch as the fabric builder takes it (what a loom.patch/1 file holds).
struct FabricPly {
    bool warp = true;
    double radius = 0;                  ///< the ply's tube radius
    std::vector<Vec3<double>> control;  ///< periodic uniform B-spline control points
};

/// \brief The fabric of a patch with lattice vectors \p a and \p b: every ply of \p plies
/// as a uniform B-spline strand in patch space, warp and weft apart (in the order given),
/// z scaled by \p height_scale (the yarns' crimp amplitude; 1 keeps the patch). Materials
/// and the UV size are left at their defaults. Throws Error unless a = (ax, 0, 0), b =
/// (0, by, 0) and \p height_scale is in (0, k_max_height_scale].
FabricDesc fabric_desc(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                       const std::vector<FabricPly>& plies, double height_scale = 1);

/// \brief The fabric of a woven patch (yarn/patch.h, yarn/patch_plies.h): fabric_desc of
/// its lattice and of every yarn's plies, yarn by yarn. Throws Error as fabric_desc does,
/// and unless \p plies has one entry per yarn.
FabricDesc fabric_from_patch(const yarn::Patch& patch,
                             const std::vector<yarn::PliedYarn>& plies,
                             double height_scale = 1);

/// \p set repeated nx x ny times by the lattice of \p fabric (copy (i, j) shifted by
/// (i ax, j by, 0)): the brute-force geometry two-scale rendering stands in for.
CurveSet tiled(const CurveSet& set, const FabricDesc& fabric, int nx, int ny);

}  // namespace loom::render
