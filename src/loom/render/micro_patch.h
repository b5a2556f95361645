#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <loom/render/fabric_desc.h>

struct RTCDeviceTy;
struct RTCSceneTy;
struct RTCGeometryTy;

namespace loom::render {

/// A ray-yarn intersection inside the patch (positions in the cell's coordinates).
struct MicroHit {
    float t = 0;
    Point3f p;         ///< in [0, ax) x [0, by) up to the fiber's extent
    bool warp = true;  ///< which yarns it hit
    std::uint32_t prim = 0;
    float u = 0;
    Vec3f ng;
};

/// Where a ray ends in the infinitely repeated patch.
struct MicroTrace {
    std::optional<MicroHit> hit;  ///< a yarn, or
    int exit = 0;                 ///< +1: left the slab upwards, -1: downwards, 0: lost
    Point3f origin;               ///< the ray's origin, wrapped into the cell of the hit
};

/// \brief The Embree scene of one stored patch and the walk of a ray through its
/// infinite repetition: the ray is traced cell by cell, its origin wrapped modulo the
/// lattice whenever it leaves the cell sideways, until it hits a yarn or leaves the slab
/// (the patch's z extent). The stored geometry is the patch plus those strands of its
/// eight neighbours that reach into the cell (yarns overlap the cell borders by their
/// radius), so that every yarn surface inside the cell is found there.
class MicroPatch {
public:
    /// Throws Error for a lattice that is not positive and within k_max_coordinate
    /// (accel.h), a patch without yarns and yarns that check_geometry rejects.
    explicit MicroPatch(const FabricDesc& fabric);
    ~MicroPatch();
    MicroPatch(const MicroPatch&) = delete;
    MicroPatch& operator=(const MicroPatch&) = delete;

    /// Trace from \p o (any position; it is wrapped into the cell) along unit \p d.
    MicroTrace trace(Point3f o, const Vec3f& d) const;
    /// True if a yarn lies along o + t d before the ray leaves the slab.
    bool occluded(Point3f o, const Vec3f& d) const;
    /// The curve (axis point, radius, tangent) of a hit.
    void curve_point(const MicroHit& hit, Point3f* axis, float* radius,
                     Vec3f* tangent) const;

    float z_min() const { return m_z_min; }
    float z_max() const { return m_z_max; }
    /// \brief Bytes of the stored curve data (control points, radii and strand offsets,
    /// both yarn classes): the patch's strands and those of its neighbours that reach
    /// into the cell.
    std::size_t curve_bytes() const { return m_curve_bytes; }
    /// Bytes Embree allocated for the stored patch (geometry and BVH).
    std::size_t embree_bytes() const { return m_embree_bytes; }
    /// Wraps \p p into the cell [0, ax) x [0, by).
    Point3f wrap(Point3f p) const;

private:
    /// One step of the walk: the closest hit inside the current cell, or where and how
    /// the ray leaves it.
    template <bool Occlusion>
    MicroTrace walk(Point3f o, const Vec3f& d) const;

    float m_ax, m_by, m_z_min, m_z_max;
    RTCDeviceTy* m_device = nullptr;
    RTCSceneTy* m_scene = nullptr;
    std::vector<RTCGeometryTy*> m_geometry;  ///< 0: warp, 1: weft
    std::size_t m_curve_bytes = 0, m_embree_bytes = 0;
};

}  // namespace loom::render
