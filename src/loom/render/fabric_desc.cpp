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

}  // namespace loom::render
