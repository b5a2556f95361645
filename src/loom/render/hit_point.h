#pragma once

#include <loom/render/accel.h>
#include <loom/render/material.h>
#include <loom/render/scene.h>

namespace loom::render {

/// What the integrator needs to know about a ray's hit.
struct HitPoint {
    Point3f p;
    ShadingFrame shading;  ///< surfaces: z the shading normal; fibers: the fiber frame
    Vec3f ng;              ///< unit geometric normal, turned towards the incoming ray
    Vec3f front;       ///< unit geometric normal as the shape orients it (emission side)
    float radius = 0;  ///< fibers: the curve radius at the hit
};

/// \brief The hit of the ray o + t d recorded in \p hit: for meshes the face normal and
/// the interpolated shading normal, for spheres the radial normal, for curves the fiber
/// frame (tangent from the curve's derivative, normal from Embree's hit normal made
/// orthogonal to it and turned towards -d).
HitPoint make_hit_point(const Scene& scene, const Accel& accel, const Hit& hit,
                        const Point3f& o, const Vec3f& d);

/// \brief The hit point of direction \p d on a fiber at \p p: frame x the unit tangent,
/// y the hit normal \p ng made orthogonal to it and turned towards -d.
HitPoint fiber_hit_point(const Point3f& p, const Vec3f& ng, const Vec3f& tangent,
                         float radius, const Vec3f& d);

/// \brief Where a ray leaving \p v along \p w starts so that it does not hit v's own
/// surface again: off a surface by 1e-5 of the position's magnitude on w's side; off a
/// fiber by 0.01 radius on w's side, so that a ray into the fiber (TT, a shadow ray to
/// the far side) starts just inside it and passes out unseen (curves are hit from
/// outside only, embree_geometry.h), continuing from the point where the fiber's
/// far-field BCSDF scattered it, as in Mitsuba 3. (Embree's round curves have no
/// self-intersection avoidance, and no offset along the normal gets a ray through a thin
/// fiber.)
Point3f spawn_origin(const HitPoint& v, const Vec3f& w);

}  // namespace loom::render
