#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <loom/math/vec.h>

struct RTCDeviceTy;
struct RTCSceneTy;
struct RTCGeometryTy;

namespace loom::render {

struct Scene;
struct Sphere;
struct TriangleMesh;
struct CurveSet;

/// \brief The largest magnitude of a world-space coordinate or radius that Loom traces:
/// 1e15 (the bound io's readers put on what they read). Embree asserts that a ray's
/// origin and direction are within about 1.8e18; with every vertex, control point,
/// sphere and the camera within 1e15, every ray the renderer makes is.
inline constexpr double k_max_coordinate = 1e15;

/// \brief Throws Error at \p where unless \p geometry can be traced: every position,
/// control point and sphere centre finite and of magnitude at most k_max_coordinate in
/// each coordinate, and every radius finite, >= 0 and at most k_max_coordinate. The
/// message names the first offending value and the limit ("a vertex at (1e+18, 0,
/// 0) is beyond +-1e+15, the largest world coordinate Loom renders").
void check_geometry(const std::variant<TriangleMesh, CurveSet, Sphere>& geometry,
                    const std::string& where);

/// A ray-shape intersection as Embree reports it.
struct Hit {
    float t = 0;
    int shape = -1;          ///< index into Scene::shapes
    std::uint32_t prim = 0;  ///< triangle, curve segment or 0 for a sphere
    float u = 0, v = 0;      ///< barycentrics (triangles) or segment parameter (curves)
    Vec3f ng;                ///< geometric normal, not normalised
};

/// The position and derivative of a curve at a hit: the axis point, the radius there
/// and the (unnormalised) tangent.
struct CurvePoint {
    Point3f axis;
    float radius = 0;
    Vec3f tangent;
};

/// \brief The Embree 3 scene of a Scene: one geometry per shape (all strands of a curve
/// shape in one round B-spline or round linear geometry, long B-spline segments split
/// into exact pieces (curve_split.h); spheres as Embree sphere points; triangle meshes).
/// Geometry ids are shape indices; a curve hit's prim is a piece. Thread-safe queries.
class Accel {
public:
    /// Throws Error (check_geometry, at "shape <index>") for a shape it cannot trace.
    explicit Accel(const Scene& scene);
    ~Accel();
    Accel(const Accel&) = delete;
    Accel& operator=(const Accel&) = delete;

    /// The closest hit along o + t d with t in (tnear, tfar).
    std::optional<Hit> intersect(const Point3f& o, const Vec3f& d, float tnear,
                                 float tfar) const;
    /// True if anything lies along o + t d with t in (tnear, tfar).
    bool occluded(const Point3f& o, const Vec3f& d, float tnear, float tfar) const;
    /// The curve of shape \p shape at piece \p prim, parameter \p u.
    CurvePoint curve_point(int shape, std::uint32_t prim, float u) const;

private:
    RTCDeviceTy* m_device = nullptr;
    RTCSceneTy* m_scene = nullptr;
    std::vector<RTCGeometryTy*> m_geometry;  ///< per shape
};

}  // namespace loom::render
