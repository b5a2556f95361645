#include <cmath>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/render/accel.h>
#include <loom/render/embree_geometry.h>
#include <loom/render/scene.h>

namespace loom::render {

namespace {

/// Throws unless each coordinate of \p p is finite and within k_max_coordinate.
void check_point(const Point3<float>& p, const char* what, const std::string& where) {
    for (float c : {p.x, p.y, p.z})
        if (!(std::abs(double(c)) <= k_max_coordinate))
            throw Error(fmt::format("{} at ({:g}, {:g}, {:g}) is beyond +-{:g}, the "
                                    "largest world coordinate Loom renders",
                                    what, p.x, p.y, p.z, k_max_coordinate),
                        where);
}

/// Throws unless \p r is finite, >= 0 and within k_max_coordinate.
void check_radius(float r, const std::string& where) {
    if (!(r >= 0 && double(r) <= k_max_coordinate))
        throw Error(fmt::format("a radius of {:g} is not in [0, {:g}], the radii Loom "
                                "renders",
                                r, k_max_coordinate),
                    where);
}

void check(const TriangleMesh& mesh, const std::string& where) {
    for (const Point3<float>& p : mesh.positions) check_point(p, "a vertex", where);
}

void check(const CurveSet& curves, const std::string& where) {
    for (const Point3<float>& p : curves.points) check_point(p, "a control point", where);
    for (float r : curves.radii) check_radius(r, where);
}

void check(const Sphere& sphere, const std::string& where) {
    check_point(sphere.center, "a sphere", where);
    check_radius(sphere.radius, where);
}

}  // namespace

void check_geometry(const std::variant<TriangleMesh, CurveSet, Sphere>& geometry,
                    const std::string& where) {
    std::visit([&](const auto& g) { check(g, where); }, geometry);
}

Accel::Accel(const Scene& scene) {
    for (std::size_t i = 0; i < scene.shapes.size(); ++i)
        check_geometry(scene.shapes[i].geometry, fmt::format("shape {}", i));
    m_device = new_embree_device();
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
