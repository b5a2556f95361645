#pragma once

#include <array>

#include <loom/math/vec.h>

namespace loom {

/// \brief Uniform cubic B-splines: the curve representation of Embree's and Mitsuba 3's
/// `bsplinecurve`, which assume uniform knots. Segment i of a control polygon
/// p_0..p_{n-1} is blended from p_i..p_{i+3} with the basis below, t in [0, 1]; the curve
/// is C2 and has n - 3 segments.
///
/// Works for any P with P + P, P * scalar (Point3 is used through its difference
/// vectors).
template <typename T>
constexpr std::array<T, 4> bspline_basis(T t) {
    T s = T(1) - t;
    T t2 = t * t, t3 = t2 * t;
    return {s * s * s / T(6), (T(3) * t3 - T(6) * t2 + T(4)) / T(6),
            (T(-3) * t3 + T(3) * t2 + T(3) * t + T(1)) / T(6), t3 / T(6)};
}

/// First derivative of bspline_basis with respect to t.
template <typename T>
constexpr std::array<T, 4> bspline_basis_derivative(T t) {
    T s = T(1) - t;
    return {-s * s / T(2), (T(3) * t * t - T(4) * t) / T(2),
            (T(-3) * t * t + T(2) * t + T(1)) / T(2), t * t / T(2)};
}

/// Second derivative of bspline_basis with respect to t.
template <typename T>
constexpr std::array<T, 4> bspline_basis_second_derivative(T t) {
    return {T(1) - t, T(3) * t - T(2), T(-3) * t + T(1), t};
}

namespace detail {
template <typename V, typename T>
V blend(const std::array<V, 4>& p, const std::array<T, 4>& b) {
    return p[0] * b[0] + p[1] * b[1] + p[2] * b[2] + p[3] * b[3];
}
}  // namespace detail

/// Position on one segment with control points \p p at parameter \p t in [0, 1].
template <typename T>
Vec3<T> bspline_eval(const std::array<Vec3<T>, 4>& p, T t) {
    return detail::blend(p, bspline_basis(t));
}

/// Tangent d/dt of one segment.
template <typename T>
Vec3<T> bspline_derivative(const std::array<Vec3<T>, 4>& p, T t) {
    return detail::blend(p, bspline_basis_derivative(t));
}

/// Second derivative d2/dt2 of one segment.
template <typename T>
Vec3<T> bspline_second_derivative(const std::array<Vec3<T>, 4>& p, T t) {
    return detail::blend(p, bspline_basis_second_derivative(t));
}

/// \brief The cubic Bezier control points of the same segment (exact change of basis).
/// Used to split long segments for tighter bounds and to hand curves to Bezier APIs.
template <typename T>
std::array<Vec3<T>, 4> bspline_to_bezier(const std::array<Vec3<T>, 4>& p) {
    return {(p[0] + p[1] * T(4) + p[2]) / T(6), (p[1] * T(2) + p[2]) / T(3),
            (p[1] + p[2] * T(2)) / T(3), (p[1] + p[2] * T(4) + p[3]) / T(6)};
}

/// \brief The uniform B-spline control points of a cubic Bezier segment (inverse of
/// bspline_to_bezier).
template <typename T>
std::array<Vec3<T>, 4> bezier_to_bspline(const std::array<Vec3<T>, 4>& b) {
    return {b[0] * T(6) - b[1] * T(7) + b[2] * T(2), b[1] * T(2) - b[2],
            b[2] * T(2) - b[1], b[3] * T(6) - b[2] * T(7) + b[1] * T(2)};
}

}  // namespace loom
