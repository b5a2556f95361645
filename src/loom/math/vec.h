#pragma once

#include <loom/math/scalar.h>

namespace loom {

/// \brief Storage and component-wise arithmetic shared by the 2- and 3-component types.
///
/// Vec3 (directions, differences), Point3 (positions) and Normal3 are distinct types over
/// the same storage, so that a point cannot be normalised and two points cannot be added
/// by accident. Templated on the scalar so the same geometry runs on float, double and
/// Dual<N>.
template <template <typename> class Child, typename T>
struct Tuple3 {
    T x{}, y{}, z{};

    constexpr Tuple3() = default;
    constexpr Tuple3(T x_, T y_, T z_) : x(x_), y(y_), z(z_) {}

    constexpr T operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
    constexpr T& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }

    constexpr Child<T> operator*(T s) const { return {x * s, y * s, z * s}; }
    constexpr Child<T> operator/(T s) const { return {x / s, y / s, z / s}; }
    constexpr Child<T> operator-() const { return {-x, -y, -z}; }
    bool operator==(const Tuple3& o) const { return x == o.x && y == o.y && z == o.z; }
};

template <typename T>
struct Vec3 : Tuple3<Vec3, T> {
    using Tuple3<Vec3, T>::Tuple3;
    using Tuple3<Vec3, T>::operator-;
    constexpr Vec3 operator+(const Vec3& o) const {
        return {this->x + o.x, this->y + o.y, this->z + o.z};
    }
    constexpr Vec3 operator-(const Vec3& o) const {
        return {this->x - o.x, this->y - o.y, this->z - o.z};
    }
    Vec3& operator+=(const Vec3& o) { return *this = *this + o; }
};

template <typename T>
struct Normal3 : Tuple3<Normal3, T> {
    using Tuple3<Normal3, T>::Tuple3;
    constexpr explicit Normal3(const Vec3<T>& v) : Tuple3<Normal3, T>(v.x, v.y, v.z) {}
    constexpr explicit operator Vec3<T>() const { return {this->x, this->y, this->z}; }
};

template <typename T>
struct Point3 : Tuple3<Point3, T> {
    using Tuple3<Point3, T>::Tuple3;
    using Tuple3<Point3, T>::operator-;
    constexpr Point3 operator+(const Vec3<T>& v) const {
        return {this->x + v.x, this->y + v.y, this->z + v.z};
    }
    constexpr Point3 operator-(const Vec3<T>& v) const {
        return {this->x - v.x, this->y - v.y, this->z - v.z};
    }
    constexpr Vec3<T> operator-(const Point3& p) const {
        return {this->x - p.x, this->y - p.y, this->z - p.z};
    }
};

template <template <typename> class C, typename T>
constexpr C<T> operator*(T s, const Tuple3<C, T>& v) {
    return {s * v.x, s * v.y, s * v.z};
}

template <typename T>
constexpr T dot(const Vec3<T>& a, const Vec3<T>& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <typename T>
constexpr T dot(const Normal3<T>& n, const Vec3<T>& v) {
    return n.x * v.x + n.y * v.y + n.z * v.z;
}
template <typename T>
constexpr Vec3<T> cross(const Vec3<T>& a, const Vec3<T>& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <typename T>
T length_squared(const Vec3<T>& v) {
    return dot(v, v);
}
template <typename T>
T length(const Vec3<T>& v) {
    using std::sqrt;
    return sqrt(dot(v, v));
}
template <typename T>
Vec3<T> normalize(const Vec3<T>& v) {
    return v / length(v);
}
template <typename T>
T distance(const Point3<T>& a, const Point3<T>& b) {
    return length(a - b);
}

/// 2-component vector and point; samples in [0,1)^2 are Point2.
template <typename T>
struct Vec2 {
    T x{}, y{};
    constexpr Vec2 operator+(const Vec2& o) const { return {x + o.x, y + o.y}; }
    constexpr Vec2 operator-(const Vec2& o) const { return {x - o.x, y - o.y}; }
    constexpr Vec2 operator*(T s) const { return {x * s, y * s}; }
    constexpr bool operator==(const Vec2&) const = default;
};
template <typename T>
struct Point2 {
    T x{}, y{};
    constexpr T operator[](int i) const { return i == 0 ? x : y; }
    constexpr bool operator==(const Point2&) const = default;
};

using Vec3f = Vec3<Float>;
using Point3f = Point3<Float>;
using Normal3f = Normal3<Float>;
using Vec2f = Vec2<Float>;
using Point2f = Point2<Float>;

}  // namespace loom
