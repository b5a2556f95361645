#include <Eigen/Geometry>
#include <cmath>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/render/accel.h>
#include <loom/render/camera.h>

namespace loom::render {

Camera::Camera(const CameraDesc& desc)
    : m_width(float(desc.width)), m_height(float(desc.height)) {
    require(desc.width >= 1 && desc.height >= 1 && desc.width <= 16384
                && desc.height <= 16384,
            "film size must be 1 to 16384 pixels per side", "film");
    require(std::isfinite(desc.fov_deg) && desc.fov_deg > 0 && desc.fov_deg < 180,
            "fov must be in (0, 180) degrees", "sensor");
    require(desc.to_world.allFinite(), "camera transform must be finite", "sensor");
    const Eigen::Vector3d origin = desc.to_world.topRightCorner<3, 1>();
    require(origin.cwiseAbs().maxCoeff() <= k_max_coordinate,
            fmt::format("the camera's origin ({:g}, {:g}, {:g}) is beyond +-{:g}, the "
                        "largest world coordinate Loom renders",
                        origin.x(), origin.y(), origin.z(), k_max_coordinate),
            "sensor");
    // Ray directions are normalised, so the 3x3 part may be scaled: to a largest entry
    // of 1, where float products cannot overflow. A singular one would give zero (or
    // NaN) directions.
    const Eigen::Matrix3d linear = desc.to_world.topLeftCorner<3, 3>();
    const double largest = linear.cwiseAbs().maxCoeff();
    require(largest > 0 && std::abs((linear / largest).determinant()) >= 1e-6,
            "the camera's to_world is singular (its 3x3 part maps some direction to "
            "nearly zero)",
            "sensor");
    const float t = std::tan(float(desc.fov_deg * Pi / 360));
    const float aspect = m_width / m_height;
    m_tan_x = desc.fov_along_x ? t : t * aspect;
    m_tan_y = desc.fov_along_x ? t / aspect : t;
    m_rotation = (linear / largest).cast<float>();
    m_origin = origin.cast<float>();
}

void Camera::generate(Point2f film, Point3f* origin, Vec3f* direction) const {
    const Eigen::Vector3f local((1 - 2 * film.x / m_width) * m_tan_x,
                                (1 - 2 * film.y / m_height) * m_tan_y, 1);
    const Eigen::Vector3f d = (m_rotation * local).normalized();
    *origin = {m_origin.x(), m_origin.y(), m_origin.z()};
    *direction = {d.x(), d.y(), d.z()};
}

Eigen::Matrix4d look_at(const Eigen::Vector3d& origin, const Eigen::Vector3d& target,
                        Eigen::Vector3d up) {
    Eigen::Vector3d dir = target - origin;
    if (dir.squaredNorm() == 0) throw Error("origin and target are the same point");
    dir.normalize();
    if (up.squaredNorm() == 0) {
        const double sign = std::copysign(1.0, dir.z()), a = -1 / (sign + dir.z());
        up = {1 + sign * dir.x() * dir.x() * a, sign * dir.x() * dir.y() * a,
              -sign * dir.x()};
    }
    Eigen::Vector3d left = up.cross(dir);
    if (left.norm() <= 1e-9 * up.norm()) throw Error("up is parallel to the view");
    left.normalize();
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.block<3, 1>(0, 0) = left;
    m.block<3, 1>(0, 1) = dir.cross(left);
    m.block<3, 1>(0, 2) = dir;
    m.block<3, 1>(0, 3) = origin;
    return m;
}

Point2f sample_pixel_filter(PixelFilter filter, Rng& rng) {
    const Point2f u{rng.uniform_float(), rng.uniform_float()};
    return sample_pixel_filter(filter, u, rng);
}

Point2f sample_pixel_filter(PixelFilter filter, Point2f u, Rng& rng) {
    if (filter == PixelFilter::Box) return u;
    // Box-Muller pairs until both fall within the truncation radius (99.99 % first try).
    for (;;) {
        const float r = 0.5f * std::sqrt(-2 * std::log(1 - u.x));
        const float a = 2 * float(Pi) * u.y;
        const float x = r * std::cos(a), y = r * std::sin(a);
        if (std::abs(x) <= 2 && std::abs(y) <= 2) return {0.5f + x, 0.5f + y};
        u = {rng.uniform_float(), rng.uniform_float()};
    }
}

}  // namespace loom::render
