#include <algorithm>
#include <atomic>
#include <cmath>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/render/accel.h>
#include <loom/render/embree_geometry.h>
#include <loom/render/micro_patch.h>

namespace loom::render {

namespace {

/// Counts the bytes Embree holds for one device (its memory monitor callback).
bool count_bytes(void* user, ssize_t bytes, bool) {
    static_cast<std::atomic<long long>*>(user)->fetch_add(bytes);
    return true;
}

/// The strands of \p set in the cell's 3 x 3 neighbourhood (copies shifted by i a + j b)
/// whose bounds (control points grown by the radius; a B-spline lies in their hull)
/// reach into the cell [0, ax] x [0, by].
CurveSet cell_strands(const CurveSet& set, float ax, float by) {
    CurveSet out;
    out.basis = set.basis;
    for (std::size_t s = 0; s < set.strand_count(); ++s) {
        float lo[2] = {1e30f, 1e30f}, hi[2] = {-1e30f, -1e30f};
        for (std::uint32_t k = set.strand_begin[s]; k < set.strand_end(s); ++k)
            for (int c = 0; c < 2; ++c) {
                lo[c] = std::min(lo[c], set.points[k][c] - set.radii[k]);
                hi[c] = std::max(hi[c], set.points[k][c] + set.radii[k]);
            }
        for (int i = -1; i <= 1; ++i)
            for (int j = -1; j <= 1; ++j) {
                const float dx = float(i) * ax, dy = float(j) * by;
                if (hi[0] + dx < 0 || lo[0] + dx > ax || hi[1] + dy < 0
                    || lo[1] + dy > by)
                    continue;
                out.strand_begin.push_back(std::uint32_t(out.points.size()));
                for (std::uint32_t k = set.strand_begin[s]; k < set.strand_end(s); ++k) {
                    out.points.push_back(
                        {set.points[k].x + dx, set.points[k].y + dy, set.points[k].z});
                    out.radii.push_back(set.radii[k]);
                }
            }
    }
    return out;
}

}  // namespace

MicroPatch::MicroPatch(const FabricDesc& f) : m_ax(f.ax), m_by(f.by) {
    require(f.ax > 0 && f.by > 0 && f.ax <= k_max_coordinate && f.by <= k_max_coordinate,
            fmt::format("the patch lattice must be positive and at most {:g}",
                        k_max_coordinate),
            "fabric");
    require(f.warp.strand_count() + f.weft.strand_count() > 0, "the patch has no yarns",
            "fabric");
    check_geometry(f.warp, "fabric warp");
    check_geometry(f.weft, "fabric weft");
    m_z_min = 1e30f;
    m_z_max = -1e30f;
    for (const CurveSet* set : {&f.warp, &f.weft}) {
        for (std::size_t k = 0; k < set->points.size(); ++k) {
            m_z_min = std::min(m_z_min, set->points[k].z - set->radii[k]);
            m_z_max = std::max(m_z_max, set->points[k].z + set->radii[k]);
        }
    }
    std::atomic<long long> bytes{0};  // the monitor is removed before this goes
    m_device = new_embree_device();
    rtcSetDeviceMemoryMonitorFunction(m_device, count_bytes, &bytes);
    m_scene = rtcNewScene(m_device);
    rtcSetSceneBuildQuality(m_scene, RTC_BUILD_QUALITY_HIGH);
    for (const CurveSet* set : {&f.warp, &f.weft}) {
        const CurveSet stored = cell_strands(*set, f.ax, f.by);
        m_curve_bytes += stored.points.size() * (sizeof(Point3<float>) + sizeof(float))
                         + stored.strand_begin.size() * sizeof(std::uint32_t);
        RTCGeometry g = bspline_geometry(m_device, stored);
        rtcCommitGeometry(g);
        rtcAttachGeometryByID(m_scene, g, unsigned(m_geometry.size()));
        m_geometry.push_back(g);
    }
    rtcCommitScene(m_scene);
    m_embree_bytes = std::size_t(std::max(0LL, bytes.load()));
    rtcSetDeviceMemoryMonitorFunction(m_device, nullptr, nullptr);
}

MicroPatch::~MicroPatch() {
    for (RTCGeometry g : m_geometry) rtcReleaseGeometry(g);
    if (m_scene) rtcReleaseScene(m_scene);
    if (m_device) rtcReleaseDevice(m_device);
}

Point3f MicroPatch::wrap(Point3f p) const {
    p.x -= m_ax * std::floor(p.x / m_ax);
    p.y -= m_by * std::floor(p.y / m_by);
    if (p.x >= m_ax) p.x = 0;  // floor rounding at the upper border
    if (p.y >= m_by) p.y = 0;
    return p;
}

template <bool Occlusion>
MicroTrace MicroPatch::walk(Point3f o, const Vec3f& d) const {
    o = wrap(o);
    constexpr float inf = std::numeric_limits<float>::infinity();
    // A ray nearly parallel to the cloth can cross thousands of cells; past that it is
    // taken as lost in the cloth (absorbed), as almost surely it would be.
    for (int cell = 0; cell < 4096; ++cell) {
        const float tx = d.x > 0 ? (m_ax - o.x) / d.x : d.x < 0 ? -o.x / d.x : inf;
        const float ty = d.y > 0 ? (m_by - o.y) / d.y : d.y < 0 ? -o.y / d.y : inf;
        const float tz = d.z > 0   ? (m_z_max - o.z) / d.z
                         : d.z < 0 ? (m_z_min - o.z) / d.z
                                   : inf;
        const float t_exit = std::max(0.0f, std::min({tx, ty, tz}));
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        if constexpr (Occlusion) {
            RTCRay ray{};
            ray.org_x = o.x, ray.org_y = o.y, ray.org_z = o.z;
            ray.dir_x = d.x, ray.dir_y = d.y, ray.dir_z = d.z;
            ray.tnear = 0;
            ray.tfar = t_exit;
            ray.mask = ~0u;
            rtcOccluded1(m_scene, &context, &ray);
            if (ray.tfar < 0) return {MicroHit{}, 0, o};
        } else {
            RTCRayHit rh{};
            rh.ray.org_x = o.x, rh.ray.org_y = o.y, rh.ray.org_z = o.z;
            rh.ray.dir_x = d.x, rh.ray.dir_y = d.y, rh.ray.dir_z = d.z;
            rh.ray.tnear = 0;
            rh.ray.tfar = t_exit;
            rh.ray.mask = ~0u;
            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
            rtcIntersect1(m_scene, &context, &rh);
            if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
                const float t = rh.ray.tfar;
                return {MicroHit{t, o + d * t, rh.hit.geomID == 0, rh.hit.primID,
                                 rh.hit.u, Vec3f(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z)},
                        0, o};
            }
        }
        if (tz <= std::min(tx, ty)) return {std::nullopt, d.z > 0 ? 1 : -1, o};
        // Into the neighbouring cell: the same stored patch, the origin wrapped.
        o = o + d * t_exit;
        // (A ray moving in -x enters at x = ax, the cell's far border.)
        if (tx <= ty)
            o.x = d.x > 0 ? 0 : m_ax;
        else
            o.y = d.y > 0 ? 0 : m_by;
    }
    return {std::nullopt, 0, o};
}

MicroTrace MicroPatch::trace(Point3f o, const Vec3f& d) const {
    return walk<false>(o, d);
}

bool MicroPatch::occluded(Point3f o, const Vec3f& d) const {
    const MicroTrace t = walk<true>(o, d);
    return t.exit == 0;  // blocked by a yarn, or lost in the cloth
}

void MicroPatch::curve_point(const MicroHit& hit, Point3f* axis, float* radius,
                             Vec3f* tangent) const {
    float p[4], dp[4];
    rtcInterpolate1(m_geometry[hit.warp ? 0 : 1], hit.prim, hit.u, 0,
                    RTC_BUFFER_TYPE_VERTEX, 0, p, dp, nullptr, 4);
    *axis = {p[0], p[1], p[2]};
    *radius = p[3];
    *tangent = {dp[0], dp[1], dp[2]};
}

}  // namespace loom::render
