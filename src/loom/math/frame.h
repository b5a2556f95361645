#pragma once

#include <loom/math/vec.h>

namespace loom {

/// \brief An orthonormal basis (x, y, z); to_local() expresses a world vector in it and
/// to_world() maps back. Rows are the basis vectors, so the two are transposes.
template <typename T>
struct Frame {
    Vec3<T> x{T(1), T(0), T(0)}, y{T(0), T(1), T(0)}, z{T(0), T(0), T(1)};

    constexpr Frame() = default;
    constexpr Frame(const Vec3<T>& x_, const Vec3<T>& y_, const Vec3<T>& z_)
        : x(x_), y(y_), z(z_) {}

    /// A frame whose z axis is the unit vector \p n (Duff et al. 2017, branchless).
    static Frame from_z(const Vec3<T>& n) {
        using std::copysign;
        T sign = copysign(T(1), n.z);
        T a = T(-1) / (sign + n.z);
        T b = n.x * n.y * a;
        return {Vec3<T>(T(1) + sign * n.x * n.x * a, sign * b, -sign * n.x),
                Vec3<T>(b, sign + n.y * n.y * a, -n.y), n};
    }

    /// A frame with x = \p x and y = the part of \p y orthogonal to it; both unit-length
    /// results. \p y must not be parallel to \p x.
    static Frame from_xy(const Vec3<T>& x_, const Vec3<T>& y_) {
        Vec3<T> yo = normalize(y_ - x_ * dot(x_, y_));
        return {x_, yo, cross(x_, yo)};
    }

    Vec3<T> to_local(const Vec3<T>& v) const { return {dot(v, x), dot(v, y), dot(v, z)}; }
    Vec3<T> to_world(const Vec3<T>& v) const { return x * v.x + y * v.y + z * v.z; }
};

}  // namespace loom
