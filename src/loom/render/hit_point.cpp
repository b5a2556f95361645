#include <algorithm>
#include <cmath>

#include <loom/render/emitters.h>
#include <loom/render/hit_point.h>

namespace loom::render {

namespace {

Vec3f shading_normal(const TriangleMesh& mesh, const Hit& hit, const Vec3f& face) {
    if (mesh.normals.empty()) return face;
    const auto& tri = mesh.triangles[hit.prim];
    const float b1 = hit.u, b2 = hit.v, b0 = 1 - b1 - b2;
    auto normal = [&](int k) {
        const auto& q = mesh.normals[tri[std::size_t(k)]];
        return Vec3f(q.x, q.y, q.z);
    };
    // Vertex normals that point apart can cancel inside the triangle; there, as where
    // the mesh gave none, the face's normal shades (pbrt-v4 does the same).
    const Vec3f n = normal(0) * b0 + normal(1) * b1 + normal(2) * b2;
    const float n2 = length_squared(n);
    return n2 > 1e-12f && std::isfinite(n2) ? n / std::sqrt(n2) : face;
}

}  // namespace

HitPoint make_hit_point(const Scene& scene, const Accel& accel, const Hit& hit,
                        const Point3f& o, const Vec3f& d) {
    const Shape& shape = scene.shapes[std::size_t(hit.shape)];
    HitPoint v;
    v.p = o + d * hit.t;
    if (const auto* mesh = std::get_if<TriangleMesh>(&shape.geometry)) {
        v.front = triangle_normal(*mesh, hit.prim);
        v.shading.frame = Frame<float>::from_z(shading_normal(*mesh, hit, v.front));
    } else if (const auto* sphere = std::get_if<Sphere>(&shape.geometry)) {
        v.front = normalize(
            v.p - Point3f(sphere->center.x, sphere->center.y, sphere->center.z));
        v.shading.frame = Frame<float>::from_z(v.front);
    } else {
        const CurvePoint cp = accel.curve_point(hit.shape, hit.prim, hit.u);
        return fiber_hit_point(v.p, hit.ng, cp.tangent, cp.radius, d);
    }
    v.ng = dot(d, v.front) <= 0 ? v.front : -v.front;
    return v;
}

HitPoint fiber_hit_point(const Point3f& p, const Vec3f& ng, const Vec3f& tangent,
                         float radius, const Vec3f& d) {
    HitPoint v;
    v.p = p;
    const Vec3f t = normalize(tangent);
    Vec3f n = ng - t * dot(ng, t);
    if (dot(n, d) > 0) n = -n;
    v.front = v.ng = normalize(n);
    v.shading.frame = Frame<float>::from_xy(t, v.front);
    v.shading.fiber = true;
    v.radius = radius;
    return v;
}

Point3f spawn_origin(const HitPoint& v, const Vec3f& w) {
    const float scale =
        1e-5f * std::max({1.0f, std::abs(v.p.x), std::abs(v.p.y), std::abs(v.p.z)});
    const float wn = dot(w, v.ng);
    if (!v.shading.fiber) return v.p + v.ng * (wn >= 0 ? scale : -scale);
    // Outwards, off the fiber by a hundredth of the radius plus a few float steps of the
    // position; the rest of Embree's error on thin round curves (up to a few percent of
    // the radius) is harmless there, as a ray that starts inside passes out unseen
    // (curves are hit from outside only). Inwards (TT, a shadow ray to the far side), a
    // tenth of the radius in, so that the ray surely starts inside and crosses the fiber
    // unseen.
    if (wn >= 0) return v.p + v.ng * (0.01f * v.radius + 0.1f * scale);
    return v.p - v.ng * (0.1f * v.radius + 0.1f * scale);
}

}  // namespace loom::render
