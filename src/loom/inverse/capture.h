#pragma once

#include <optional>
#include <string>
#include <vector>

#include <loom/render/scene.h>

namespace loom::inverse {

/// \brief The most turns a StraightThread's plies may make (axis length / |pitch|): each
/// ply's B-spline fit takes 8 control points a turn and solves a dense system of them,
/// so the work grows with the cube of the turns.
inline constexpr double k_max_thread_turns = 100;

/// \brief A straight plied thread (supplement eqs. 6-7): K plies of radius ply_radius on
/// a helix of radius thread_radius - ply_radius around the axis from \c start to \c end,
/// one turn per |pitch| of axis length (the sign of pitch is the twist).
struct StraightThread {
    Point3<double> start{0, -1, 0}, end{0, 1, 0};
    double thread_radius = 0.1;
    int plies = 2;
    double ply_radius = 0;  ///< 0: packed, R sin(pi/K) / (1 + sin(pi/K))
    double pitch = 0.8;

    /// Throws Error naming the first setting out of range, including more than
    /// k_max_thread_turns turns.
    void validate() const;
};

/// The plies of \p thread as uniform cubic B-splines (the form Embree renders).
render::CurveSet straight_thread_curves(const StraightThread& thread);

/// \brief One photograph of the thread: what the camera saw, linear radiance, and
/// everything needed to render it again (camera, lights, light-emitting shapes).
struct Photo {
    std::string name;
    render::Image image;                ///< linear RGB, exposure already applied
    std::optional<render::Image> mask;  ///< > 0.5 where the loss counts
    render::CameraDesc camera;
    std::vector<render::Light> lights;    ///< point and directional lights, environment
    std::vector<render::Shape> emitters;  ///< area lights (meshes with Shape::emitted)
};

/// \brief A capture (`loom.capture/1`, docs/capture.md): photos of one thread and its
/// geometry, in the photos' world units.
struct Capture {
    std::vector<Photo> photos;
    render::CurveSet thread;   ///< the plies
    double thread_radius = 0;  ///< the scale the thread BCSDF's lengths refer to
};

}  // namespace loom::inverse
