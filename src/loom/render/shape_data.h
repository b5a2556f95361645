#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <loom/math/vec.h>

namespace loom::render {

/// \brief A triangle mesh as plain arrays (what OBJ and PLY files hold). Normals and
/// UVs are either empty or one per position.
struct TriangleMesh {
    std::vector<Point3<float>> positions;
    std::vector<Normal3<float>> normals;
    std::vector<Point2<float>> uvs;
    std::vector<std::array<std::uint32_t, 3>> triangles;
};

/// How the control points of a curve set are interpolated.
enum class CurveBasis {
    Bspline,  ///< uniform cubic B-spline (Mitsuba's bsplinecurve, Embree's ROUND_BSPLINE)
    Linear,   ///< straight segments between the points (Mitsuba's linearcurve)
};

/// \brief Strands of round curves: control points with a radius each, strands stored
/// one after another. Strand i uses controls [strand_begin[i], strand_begin[i + 1])
/// (the last one up to controls.size()).
struct CurveSet {
    CurveBasis basis = CurveBasis::Bspline;
    std::vector<Point3<float>> points;
    std::vector<float> radii;  ///< one per point
    std::vector<std::uint32_t> strand_begin;

    std::size_t strand_count() const { return strand_begin.size(); }
    std::uint32_t strand_end(std::size_t i) const {
        return i + 1 < strand_begin.size() ? strand_begin[i + 1]
                                           : std::uint32_t(points.size());
    }
};

/// A sphere (Mitsuba's `sphere`): exact, not tessellated.
struct Sphere {
    Point3<float> center;
    float radius = 1;
};

}  // namespace loom::render
