#include <embree3/rtcore.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <loom/core/error.h>
#include <loom/render/accel.h>
#include <loom/render/curve_split.h>
#include <loom/render/scene.h>

namespace loom::render {

namespace {

void report_embree_error(void*, RTCError code, const char* message) {
    spdlog::error("embree: error {}: {}", int(code), message ? message : "");
}

RTCGeometry mesh_geometry(RTCDevice device, const TriangleMesh& mesh) {
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                3 * sizeof(float), mesh.positions.size()));
    for (std::size_t i = 0; i < mesh.positions.size(); ++i)
        for (int c = 0; c < 3; ++c) v[3 * i + std::size_t(c)] = mesh.positions[i][c];
    auto* idx = static_cast<std::uint32_t*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(std::uint32_t), mesh.triangles.size()));
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
        for (int c = 0; c < 3; ++c) idx[3 * i + std::size_t(c)] = mesh.triangles[i][c];
    return g;
}

RTCGeometry linear_geometry(RTCDevice device, const CurveSet& curves) {
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_ROUND_LINEAR_CURVE);
    auto* v = static_cast<float*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                                4 * sizeof(float), curves.points.size()));
    for (std::size_t i = 0; i < curves.points.size(); ++i) {
        for (int c = 0; c < 3; ++c) v[4 * i + std::size_t(c)] = curves.points[i][c];
        v[4 * i + 3] = curves.radii[i];
    }
    std::vector<std::uint32_t> starts;
    for (std::size_t s = 0; s < curves.strand_count(); ++s)
        for (std::uint32_t i = curves.strand_begin[s]; i + 1 < curves.strand_end(s); ++i)
            starts.push_back(i);
    auto* idx = static_cast<std::uint32_t*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT,
                                sizeof(std::uint32_t), starts.size()));
    std::copy(starts.begin(), starts.end(), idx);
    return g;
}

/// Round B-splines, every segment split into split_count() exact pieces with their own
/// four control points (so pieces are independent Embree primitives).
RTCGeometry bspline_geometry(RTCDevice device, const CurveSet& curves) {
    std::vector<CubicControls> pieces;
    for (std::size_t s = 0; s < curves.strand_count(); ++s)
        for (std::uint32_t i = curves.strand_begin[s]; i + 3 < curves.strand_end(s);
             ++i) {
            CubicControls p;
            for (int k = 0; k < 4; ++k) {
                const auto& q = curves.points[i + std::uint32_t(k)];
                p.row(k) << q.x, q.y, q.z, curves.radii[i + std::uint32_t(k)];
            }
            const int n = split_count(p);
            for (int j = 0; j < n; ++j)
                pieces.push_back(n == 1 ? p
                                        : bspline_subsegment(p, float(j) / float(n),
                                                             float(j + 1) / float(n)));
        }
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_ROUND_BSPLINE_CURVE);
    auto* v = static_cast<float*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                                4 * sizeof(float), 4 * pieces.size()));
    auto* idx = static_cast<std::uint32_t*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT,
                                sizeof(std::uint32_t), pieces.size()));
    for (std::size_t j = 0; j < pieces.size(); ++j) {
        idx[j] = std::uint32_t(4 * j);
        for (int k = 0; k < 4; ++k)
            for (int c = 0; c < 4; ++c)
                v[16 * j + 4 * std::size_t(k) + std::size_t(c)] = pieces[j](k, c);
    }
    return g;
}

RTCGeometry sphere_geometry(RTCDevice device, const Sphere& sphere) {
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), 1));
    for (int c = 0; c < 3; ++c) v[c] = sphere.center[c];
    v[3] = sphere.radius;
    return g;
}

}  // namespace

Accel::Accel(const Scene& scene) {
    m_device = rtcNewDevice("verbose=0");
    require(
        m_device != nullptr,
        fmt::format("Embree could not start (error {})", int(rtcGetDeviceError(nullptr))),
        "render");
    rtcSetDeviceErrorFunction(m_device, report_embree_error, nullptr);
    m_scene = rtcNewScene(m_device);
    rtcSetSceneBuildQuality(m_scene, RTC_BUILD_QUALITY_HIGH);
    for (std::size_t i = 0; i < scene.shapes.size(); ++i) {
        RTCGeometry g = std::visit(
            [&](const auto& geometry) {
                using T = std::decay_t<decltype(geometry)>;
                if constexpr (std::is_same_v<T, TriangleMesh>)
                    return mesh_geometry(m_device, geometry);
                else if constexpr (std::is_same_v<T, CurveSet>)
                    return geometry.basis == CurveBasis::Bspline
                               ? bspline_geometry(m_device, geometry)
                               : linear_geometry(m_device, geometry);
                else
                    return sphere_geometry(m_device, geometry);
            },
            scene.shapes[i].geometry);
        rtcCommitGeometry(g);
        rtcAttachGeometryByID(m_scene, g, unsigned(i));
        m_geometry.push_back(g);
    }
    rtcCommitScene(m_scene);
}

Accel::~Accel() {
    for (RTCGeometry g : m_geometry) rtcReleaseGeometry(g);
    if (m_scene) rtcReleaseScene(m_scene);
    if (m_device) rtcReleaseDevice(m_device);
}

std::optional<Hit> Accel::intersect(const Point3f& o, const Vec3f& d, float tnear,
                                    float tfar) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh{};
    rh.ray.org_x = o.x;
    rh.ray.org_y = o.y;
    rh.ray.org_z = o.z;
    rh.ray.dir_x = d.x;
    rh.ray.dir_y = d.y;
    rh.ray.dir_z = d.z;
    rh.ray.tnear = tnear;
    rh.ray.tfar = tfar;
    rh.ray.mask = ~0u;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(m_scene, &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
    return Hit{rh.ray.tfar, int(rh.hit.geomID), rh.hit.primID,
               rh.hit.u,    rh.hit.v,           {rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z}};
}

bool Accel::occluded(const Point3f& o, const Vec3f& d, float tnear, float tfar) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRay ray{};
    ray.org_x = o.x;
    ray.org_y = o.y;
    ray.org_z = o.z;
    ray.dir_x = d.x;
    ray.dir_y = d.y;
    ray.dir_z = d.z;
    ray.tnear = tnear;
    ray.tfar = tfar;
    ray.mask = ~0u;
    rtcOccluded1(m_scene, &context, &ray);
    return ray.tfar < 0;  // Embree sets tfar = -inf on a hit
}

CurvePoint Accel::curve_point(int shape, std::uint32_t prim, float u) const {
    float p[4], dp[4];
    rtcInterpolate1(m_geometry[std::size_t(shape)], prim, u, 0, RTC_BUFFER_TYPE_VERTEX, 0,
                    p, dp, nullptr, 4);
    return {{p[0], p[1], p[2]}, p[3], {dp[0], dp[1], dp[2]}};
}

}  // namespace loom::render
