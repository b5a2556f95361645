#pragma once

#include <loom/core/rng.h>
#include <loom/render/scene.h>

namespace loom::render {

/// \brief Primary rays of a pinhole camera (Mitsuba's `perspective`, see CameraDesc):
/// film position (x, y) in pixels, (0, 0) the top-left corner, maps to the local
/// direction ((1 - 2x/W) tan(fov_x / 2), (1 - 2y/H) tan(fov_y / 2), 1), so that the
/// image's left is the camera's +x and its top is +y.
class Camera {
public:
    /// Throws Error for a film outside 1 to 16384 pixels per side, a fov outside (0,
    /// 180), a to_world that is not finite or whose 3x3 part is singular, and an origin
    /// beyond k_max_coordinate (accel.h).
    explicit Camera(const CameraDesc& desc);

    /// Origin and unit direction of the ray through film position \p film.
    void generate(Point2f film, Point3f* origin, Vec3f* direction) const;

private:
    Eigen::Matrix3f m_rotation;
    Eigen::Vector3f m_origin;
    float m_tan_x, m_tan_y, m_width, m_height;
};

/// \brief Mitsuba's Transform4f::look_at: with d = normalize(target - origin),
/// left = normalize(cross(up, d)) and u = cross(d, left), the columns [left, u, d,
/// origin] (the camera looks along +z, image left is +x). A zero \p up is chosen
/// perpendicular to d as Mitsuba does (the first vector of Duff et al. 2017's basis).
/// Throws Error (without a place; callers add theirs) when origin equals target or up is
/// parallel to the view.
Eigen::Matrix4d look_at(const Eigen::Vector3d& origin, const Eigen::Vector3d& target,
                        Eigen::Vector3d up);

/// \brief An offset in pixels from a pixel's corner for one sample, drawn from \p filter
/// (filter importance sampling: every sample has weight 1 and lands in its own pixel's
/// estimate, so tiles are independent). Box: uniform in the pixel; gaussian: the pixel
/// centre plus a normal offset of standard deviation 0.5, truncated at 2.
Point2f sample_pixel_filter(PixelFilter filter, Rng& rng);

/// The same from the uniform point \p u in [0, 1)^2 (a stratified pattern stays
/// stratified through the map); \p rng serves only the rare rejected Gaussian tail.
Point2f sample_pixel_filter(PixelFilter filter, Point2f u, Rng& rng);

}  // namespace loom::render
