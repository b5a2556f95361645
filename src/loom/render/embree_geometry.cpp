#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <loom/core/error.h>
#include <loom/render/curve_split.h>
#include <loom/render/embree_geometry.h>

namespace loom::render {

namespace {

void report_embree_error(void*, RTCError code, const char* message) {
    spdlog::error("embree: error {}: {}", int(code), message ? message : "");
}

/// Rejects the hits on a curve's inside (the ray and the outward normal pointing the same
/// way): a ray that starts inside a fiber passes out through it.
void cull_backfaces(const RTCFilterFunctionNArguments* args) {
    for (unsigned i = 0; i < args->N; ++i) {
        if (args->valid[i] != -1) continue;
        const float facing =
            RTCRayN_dir_x(args->ray, args->N, i) * RTCHitN_Ng_x(args->hit, args->N, i)
            + RTCRayN_dir_y(args->ray, args->N, i) * RTCHitN_Ng_y(args->hit, args->N, i)
            + RTCRayN_dir_z(args->ray, args->N, i) * RTCHitN_Ng_z(args->hit, args->N, i);
        if (facing > 0) args->valid[i] = 0;
    }
}

/// Round curves are seen from outside only (Mitsuba 3 builds Embree with curve back-face
/// culling for the same reason; hit_point.h's spawn_origin relies on it).
void see_from_outside(RTCGeometry g) {
    rtcSetGeometryIntersectFilterFunction(g, cull_backfaces);
    rtcSetGeometryOccludedFilterFunction(g, cull_backfaces);
}

}  // namespace

RTCDevice new_embree_device() {
    RTCDevice device = rtcNewDevice("verbose=0");
    require(
        device != nullptr,
        fmt::format("Embree could not start (error {})", int(rtcGetDeviceError(nullptr))),
        "render");
    rtcSetDeviceErrorFunction(device, report_embree_error, nullptr);
    return device;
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
    see_from_outside(g);
    return g;
}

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
    see_from_outside(g);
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

}  // namespace loom::render
