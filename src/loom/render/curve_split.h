#pragma once

#include <Eigen/Core>

namespace loom::render {

/// Four control points of a cubic segment, one per row: x, y, z and radius.
using CubicControls = Eigen::Matrix4f;

/// \brief The uniform cubic B-spline control points of the piece u in [a, b] of the
/// B-spline segment \p p (u in [0, 1]): the same curve, exactly (both are cubics; the
/// change of variable u = a + (b - a) s is applied in the power basis).
CubicControls bspline_subsegment(const CubicControls& p, float a, float b);

/// The uniform cubic B-spline control points of the cubic Bezier segment \p bezier.
CubicControls bezier_to_bspline(const CubicControls& bezier);

/// \brief How many pieces a B-spline segment is split into for Embree: long curved
/// segments get bounding boxes far larger than the fiber, and every ray tests many of
/// them (bench/BENCHMARKS.md: splitting made the hair ball 2.9x faster). One
/// piece per 16 radii of control-polygon length, at most 8.
int split_count(const CubicControls& p);

}  // namespace loom::render
