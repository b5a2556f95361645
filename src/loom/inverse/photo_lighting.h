#pragma once

// How each photo of a capture lights the thread: what decides which of its lobes the
// photos can tell apart (a thread's TT lobe is seen only against light from behind).

#include <Eigen/Dense>
#include <vector>

#include <loom/inverse/capture.h>

namespace loom::inverse {

/// The thread's axis: the centroid of its control points and their principal direction.
struct ThreadAxis {
    Eigen::Vector3d center = Eigen::Vector3d::Zero();
    Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  ///< unit
};

/// \brief The axis of \p thread (its longest principal direction). Throws Error for a
/// curve set without points.
ThreadAxis thread_axis(const render::CurveSet& thread);

/// \brief The largest angle, in degrees in [0, 180], between the camera and a light of
/// \p photo as seen around the thread's axis from its centre: 0 for a light beside the
/// camera, 180 for a light straight behind the thread. Point lights count by their
/// position, directional lights by where they come from, area emitters by their
/// vertices' centroid; environment lights light from everywhere and do not count.
/// -1 if the photo has no light that counts.
double light_azimuth_from_camera(const ThreadAxis& axis, const Photo& photo);

/// Light more than this far around the axis from the camera reaches it mostly through
/// the thread (the TT lobe) rather than off its front (R, TRT).
inline constexpr double k_backlit_azimuth_deg = 120;

/// True if \p photo is lit from behind the thread (light_azimuth_from_camera above
/// k_backlit_azimuth_deg).
bool is_backlit(const ThreadAxis& axis, const Photo& photo);

}  // namespace loom::inverse
