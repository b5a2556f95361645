#include "support/hair_ball.h"

#include <cmath>

#include <loom/core/rng.h>
#include <loom/math/frame.h>
#include <loom/math/sampling.h>
#include <loom/render/curve_split.h>

namespace loom::render {

CurveSet make_hair_ball(const HairBallParams& params) {
    CurveSet set;
    set.basis = CurveBasis::Bspline;
    for (int c = 0; c < params.curves; ++c) {
        Rng rng(params.seed, std::uint64_t(c));
        // A great circle: the plane through the origin normal to a random axis.
        const Vec3f axis =
            sample_uniform_sphere(Point2f{rng.uniform_float(), rng.uniform_float()});
        const Frame<float> f = Frame<float>::from_z(axis);
        const float r = params.min_radius
                        + (params.max_radius - params.min_radius) * rng.uniform_float();
        const float arc =
            float(Pi / 180)
            * (params.min_arc_deg
               + (params.max_arc_deg - params.min_arc_deg) * rng.uniform_float());
        const float start = 2 * float(Pi) * rng.uniform_float();
        // Bezier points of the arc from angle start to start + arc in the plane (x, y).
        const float handle = 4.0f / 3.0f * std::tan(arc / 4);
        auto on_circle = [&](float a) { return f.x * std::cos(a) + f.y * std::sin(a); };
        auto along = [&](float a) { return f.y * std::cos(a) - f.x * std::sin(a); };
        const Vec3f b[4] = {on_circle(start) * r,
                            (on_circle(start) + along(start) * handle) * r,
                            (on_circle(start + arc) - along(start + arc) * handle) * r,
                            on_circle(start + arc) * r};
        CubicControls bezier;
        for (int k = 0; k < 4; ++k)
            bezier.row(k) << b[k].x, b[k].y, b[k].z, 0.5f * params.width;
        const CubicControls bs = bezier_to_bspline(bezier);
        set.strand_begin.push_back(std::uint32_t(set.points.size()));
        for (int k = 0; k < 4; ++k) {
            set.points.push_back({bs(k, 0), bs(k, 1), bs(k, 2)});
            set.radii.push_back(bs(k, 3));
        }
    }
    return set;
}

}  // namespace loom::render
