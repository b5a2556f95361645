#pragma once

#include <embree3/rtcore.h>

#include <loom/render/shape_data.h>

namespace loom::render {

// Embree geometry of Loom's shape data, shared by the scene accel and the two-scale
// patch. Internal to the render module.

/// An Embree device with Loom's error reporting; throws Error if Embree cannot start.
RTCDevice new_embree_device();

RTCGeometry mesh_geometry(RTCDevice device, const TriangleMesh& mesh);
/// Round linear segments; like the B-splines, hit from outside only: hits whose normal
/// faces along the ray are filtered out, so a ray from inside a fiber leaves it unseen.
RTCGeometry linear_geometry(RTCDevice device, const CurveSet& curves);
/// Round B-splines, every segment split into split_count() exact pieces with their own
/// four control points (so pieces are independent Embree primitives); hit from outside
/// only.
RTCGeometry bspline_geometry(RTCDevice device, const CurveSet& curves);
RTCGeometry sphere_geometry(RTCDevice device, const Sphere& sphere);

}  // namespace loom::render
