#pragma once

#include <cstdint>

#include <loom/render/shape_data.h>

namespace loom::render {

/// The procedural hair ball of the render benchmark (issue 7).
struct HairBallParams {
    int curves = 4096;
    float width = 0.02f;  ///< constant curve width (twice the radius)
    float min_radius = 0.75f, max_radius = 1.0f;  ///< of the sphere each arc lies on
    float min_arc_deg = 60, max_arc_deg = 120;
    std::uint64_t seed = 1;
};

/// \brief Curves, each a circular arc of random length on a random great circle of a
/// sphere of random radius about the origin, as ONE cubic segment: the arc's standard
/// Bezier approximation (handles 4/3 tan(arc / 4) r long) converted to the four uniform
/// B-spline control points of the same cubic. Reproducible from the seed.
CurveSet make_hair_ball(const HairBallParams& params);

}  // namespace loom::render
