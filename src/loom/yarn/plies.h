#pragma once

#include <span>
#include <vector>

#include <loom/math/vec.h>

namespace loom::yarn {

using Vec3d = Vec3<double>;

/// \brief Frames along a polyline by parallel transport (Bergou et al. 2010; supplement
/// eq. 8): n_{i+1} = P(t_i -> t_{i+1}) n_i, where P is the rotation about t_i x t_{i+1}
/// by the angle between them. Unlike Frenet frames they never flip at inflections or spin
/// on straight runs. One frame per vertex, with the vertex tangent the normalised mean of
/// its two segments' directions (the end vertices take their segment's), so that plies
/// built on the frames are continuous at the vertices.
struct VertexFrames {
    std::vector<Vec3d> tangent, normal, binormal;  ///< per vertex; b = t x n
};

/// \brief The frames of \p points (>= 2, no zero-length segment, no reversal between
/// segments). The first normal is \p up made perpendicular to the first tangent (any
/// perpendicular if \p up is parallel to it). Throws Error for degenerate input.
VertexFrames parallel_transport_frames(std::span<const Vec3d> points, const Vec3d& up);

/// \brief The rotation of \p v by the minimal rotation taking unit \p from to unit \p to
/// (eq. 8); v unchanged when from == to.
Vec3d parallel_transport(const Vec3d& v, const Vec3d& from, const Vec3d& to);

/// Twisted plies around a yarn centerline (Zhao et al. 2016; supplement eqs. 6-7, 9).
struct PlyParams {
    int count = 2;        ///< K plies, evenly spaced in phase
    double radius = 0.2;  ///< R_ply: helix radius (same length unit as the centerline)
    /// The helix's semi-axis along the binormal over R_ply (its semi-axis along the
    /// normal): 1 for a circular helix, more for plies around a flattened yarn.
    double aspect = 1;
    double pitch = 2.0;  ///< alpha_ply: centerline length per turn; its sign is the twist
    double phase = 0;    ///< theta_ply of ply 0, radians
    double ply_radius = 0.2;  ///< the radius of each ply's tube
};

/// \brief Points of ply \p k, C(z) = Y(z) + S_x(z) n(z) + S_y(z) b(z) (eq. 9), with
/// S = R_ply (cos, aspect sin)(2 pi z / alpha_ply + theta_ply + 2 pi k / K) (eq. 7, with
/// an elliptical helix for aspect != 1), z the arc
/// length of the centerline Y. Y and the vertex frames (\p frames) are interpolated
/// linearly along each segment (n re-orthogonalised), sampled \p per_turn times per turn
/// and at every vertex.
std::vector<Vec3d> ply_points(std::span<const Vec3d> centerline,
                              const VertexFrames& frames, const PlyParams& params, int k,
                              int per_turn = 16);

/// A uniform cubic B-spline fitted to points, and how well it fits them.
struct BsplineFit {
    std::vector<Vec3d> control;  ///< n control points: n - 3 uniform segments
    double max_error = 0;        ///< largest distance from a point to its curve position
    double rms_error = 0;
};

/// \brief Least-squares control points of a **uniform** cubic B-spline (the knots Embree
/// and Mitsuba 3 assume) with \p n_control points through \p points: point i is matched
/// to curve parameter u_i in [0, n - 3] proportional to its chord length, and the normal
/// equations (banded) are solved with a small second-difference regulariser that keeps
/// control points where the data do not constrain them. Throws Error if there are fewer
/// than 4 control points or fewer points than control points.
BsplineFit fit_uniform_bspline(std::span<const Vec3d> points, int n_control);

/// \brief Parallel-transport frames around a periodic centerline: \p points are one
/// period, continued by their copy translated by \p period. Transport around the loop
/// generally comes back rotated about the tangent (the holonomy); that angle is spread
/// evenly over the arc length, so the frames at the two ends of the period agree and
/// plies built on them tile. One frame per point plus the first one repeated at the end.
VertexFrames periodic_frames(std::span<const Vec3d> points, const Vec3d& period,
                             const Vec3d& up);

/// \brief Ply \p k around a periodic centerline (frames from periodic_frames): as
/// ply_points over one period plus the closing segment, with the pitch rounded to a
/// whole number of turns per period so the ply tiles. The last point (one period on from
/// the first) is not included. \p turns receives the number of turns per period.
std::vector<Vec3d> periodic_ply_points(std::span<const Vec3d> points, const Vec3d& period,
                                       const VertexFrames& frames,
                                       const PlyParams& params, int k, int per_turn,
                                       int* turns = nullptr);

/// \brief A periodic uniform cubic B-spline fitted to one period of points: n control
/// points c_0..c_{n-1} continued by c_{j+n} = c_j + \p period. \p control of the result
/// holds the n + 3 points c_{-1}..c_{n+1}, the form renderers take: n segments spanning
/// exactly one period (segment j on u in [j, j + 1]), so tiled copies join with C2
/// continuity.
BsplineFit fit_periodic_bspline(std::span<const Vec3d> points, const Vec3d& period,
                                int n_control);

/// Position of a uniform cubic B-spline with control points \p control at u in [0, n -
/// 3].
Vec3d eval_uniform_bspline(std::span<const Vec3d> control, double u);

}  // namespace loom::yarn
