#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <type_traits>

namespace loom {

/// The renderer's floating-point type; `-DLOOM_FLOAT_AS_DOUBLE=ON` makes it double.
/// Simulations that accumulate many samples use double explicitly.
#ifdef LOOM_FLOAT_AS_DOUBLE
using Float = double;
#else
using Float = float;
#endif

inline constexpr double Pi = std::numbers::pi;
inline constexpr double InvPi = 1 / Pi;
inline constexpr double Inv2Pi = 1 / (2 * Pi);
inline constexpr double Inv4Pi = 1 / (4 * Pi);
inline constexpr double PiOver2 = Pi / 2;
inline constexpr double Infinity = std::numeric_limits<double>::infinity();

/// \brief The plain value of a scalar: the number itself for float and double, the value
/// part for forward-mode autodiff scalars (Eigen::AutoDiffScalar). Used for branches and
/// comparisons in code templated on the scalar type, which must not depend on
/// derivatives.
template <typename T>
constexpr auto value_of(const T& x) {
    if constexpr (std::is_arithmetic_v<T>)
        return x;
    else
        return x.value();
}

/// \brief The storable scalar type of an expression: T itself for float and double. For
/// Eigen::AutoDiffScalar, whose arithmetic returns lazy expression types, autodiff.h maps
/// the expression to the plain dual number. The helpers below take any expression and
/// return its plain type, so models may pass them sub-expressions directly.
template <typename T>
struct PlainScalar {
    using type = T;
};
template <typename T>
using plain_t = typename PlainScalar<std::remove_cvref_t<T>>::type;

template <typename E>
constexpr plain_t<E> sqr(const E& e) {
    plain_t<E> x = e;
    return x * x;
}

template <typename E, typename U, typename V>
constexpr plain_t<E> clamp(const E& x, const U& lo, const V& hi) {
    using T = plain_t<E>;
    if (value_of(x) < lo) return T(lo);
    if (value_of(x) > hi) return T(hi);
    return T(x);
}

template <typename E>
plain_t<E> radians(const E& degrees) {
    using T = plain_t<E>;
    return T(degrees) * T(Pi / 180);
}

/// sqrt(max(x, 0)); returns exactly 0 (with zero derivative) for x <= 0, where a
/// derivative of sqrt would be infinite.
template <typename E>
plain_t<E> safe_sqrt(const E& x) {
    using std::sqrt;
    using T = plain_t<E>;
    if (value_of(x) <= 0) return T(0);
    return T(sqrt(T(x)));
}

/// asin of x clamped to [-1, 1]; at and beyond +-1 a constant (zero derivative: Dual
/// numbers would otherwise divide their zero derivative by sqrt(1 - x^2) = 0).
template <typename E>
plain_t<E> safe_asin(const E& x) {
    using std::asin;
    using T = plain_t<E>;
    if (value_of(x) >= 1) return T(Pi / 2);
    if (value_of(x) <= -1) return T(-Pi / 2);
    return T(asin(T(x)));
}

/// acos of x clamped to [-1, 1], constant at and beyond +-1 (see safe_asin).
template <typename E>
plain_t<E> safe_acos(const E& x) {
    using std::acos;
    using T = plain_t<E>;
    if (value_of(x) >= 1) return T(0);
    if (value_of(x) <= -1) return T(Pi);
    return T(acos(T(x)));
}

/// Wraps an angle to [-pi, pi].
template <typename E>
plain_t<E> wrap_angle(const E& angle) {
    using T = plain_t<E>;
    T phi = angle;
    while (value_of(phi) > Pi) phi -= T(2 * Pi);
    while (value_of(phi) < -Pi) phi += T(2 * Pi);
    return phi;
}

}  // namespace loom
