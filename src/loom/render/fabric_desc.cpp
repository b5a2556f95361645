#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/render/fabric_desc.h>

namespace loom::render {

FabricDesc fabric_desc(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                       const std::vector<FabricPly>& plies, double height_scale) {
    require(a.y() == 0 && a.z() == 0 && b.x() == 0 && b.z() == 0,
            "a fabric needs a patch with lattice a along x and b along y", "fabric");
    require(
        std::isfinite(height_scale) && height_scale > 0
            && height_scale <= k_max_height_scale,
        fmt::format("the fabric's height scale must be in (0, {:g}]", k_max_height_scale),
        "fabric");
    FabricDesc f;
    f.ax = float(a.x());
    f.by = float(b.y());
    for (const FabricPly& ply : plies) {
        CurveSet& set = ply.warp ? f.warp : f.weft;
        set.strand_begin.push_back(std::uint32_t(set.points.size()));
        for (const Vec3<double>& c : ply.control) {
            set.points.push_back({float(c.x), float(c.y), float(c.z * height_scale)});
            set.radii.push_back(float(ply.radius));
        }
    }
    return f;
}

FabricDesc fabric_from_patch(const yarn::Patch& patch,
                             const std::vector<yarn::PliedYarn>& plies,
                             double height_scale) {
    require(plies.size() == patch.yarns.size(),
            "a fabric needs the plies of every yarn of its patch", "fabric");
    std::vector<FabricPly> strands;
    for (std::size_t y = 0; y < plies.size(); ++y)
        for (const yarn::BsplineFit& ply : plies[y].plies)
            strands.push_back({patch.yarns[y].warp, plies[y].ply_radius, ply.control});
    return fabric_desc(patch.lattice_a, patch.lattice_b, strands, height_scale);
}

CurveSet tiled(const CurveSet& set, const FabricDesc& f, int nx, int ny) {
    CurveSet out;
    out.basis = set.basis;
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j)
            for (std::size_t s = 0; s < set.strand_count(); ++s) {
                out.strand_begin.push_back(std::uint32_t(out.points.size()));
                for (std::uint32_t k = set.strand_begin[s]; k < set.strand_end(s); ++k) {
                    const auto& q = set.points[k];
                    out.points.push_back(
                        {q.x + float(i) * f.ax, q.y + float(j) * f.by, q.z});
                    out.radii.push_back(set.radii[k]);
                }
            }
    return out;
}

UvScale uv_scale(const TriangleMesh& mesh) {
    require(!mesh.uvs.empty() && mesh.uvs.size() == mesh.positions.size(),
            "a fabric's mesh needs one UV per vertex", "fabric");
    std::vector<std::array<double, 2>> stretch;  ///< per triangle: |dp/du|, |dp/dv|
    double area = 0, su = 0, sv = 0;
    for (const auto& tri : mesh.triangles) {
        const auto& p0 = mesh.positions[tri[0]];
        const auto& t0 = mesh.uvs[tri[0]];
        Eigen::Vector3d e1, e2;
        Eigen::Matrix2d uv;
        for (int c = 0; c < 3; ++c) {
            e1[c] = double(mesh.positions[tri[1]][c]) - double(p0[c]);
            e2[c] = double(mesh.positions[tri[2]][c]) - double(p0[c]);
        }
        uv << double(mesh.uvs[tri[1]].x) - t0.x, double(mesh.uvs[tri[2]].x) - t0.x,
            double(mesh.uvs[tri[1]].y) - t0.y, double(mesh.uvs[tri[2]].y) - t0.y;
        const double det = uv.determinant(), a = 0.5 * e1.cross(e2).norm();
        if (!(std::abs(det) > 1e-12) || !(a > 0) || !std::isfinite(a)) continue;
        // [e1 e2] = [dp/du dp/dv] uv.
        Eigen::Matrix<double, 3, 2> edges;
        edges << e1, e2;
        const Eigen::Matrix<double, 3, 2> dp = edges * uv.inverse();
        stretch.push_back({dp.col(0).norm(), dp.col(1).norm()});
        area += a;
        su += a * dp.col(0).norm();
        sv += a * dp.col(1).norm();
    }
    require(area > 0 && std::isfinite(su) && std::isfinite(sv),
            "a fabric's mesh has no triangle with both area and UV area", "fabric");
    UvScale out{su / area, sv / area, 0};
    for (const auto& [du, dv] : stretch)
        out.spread =
            std::max({out.spread, std::abs(du / out.u - 1), std::abs(dv / out.v - 1)});
    return out;
}

void size_on(FabricDesc& fabric, const UvScale& scale) {
    fabric.patch_u = float(fabric.ax / scale.u);
    fabric.patch_v = float(fabric.by / scale.v);
}

}  // namespace loom::render
