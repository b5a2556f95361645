#pragma once

#include <Eigen/Core>
#include <variant>
#include <vector>

#include <loom/math/spectrum.h>
#include <loom/math/vec.h>
#include <loom/render/image.h>

namespace loom::render {

/// An isotropic point light (Mitsuba's `point`): intensity in W/sr.
struct PointLight {
    Point3<float> position;
    RGB intensity{1};
};

/// A light at infinity along one direction (Mitsuba's `directional`).
struct DirectionalLight {
    Vec3f direction{0, 0, 1};  ///< unit direction in which the light travels
    RGB irradiance{1};         ///< on a surface facing the light
};

/// A uniform environment (Mitsuba's `constant`).
struct ConstantLight {
    RGB radiance{1};
};

/// \brief A latitude-longitude environment map (Mitsuba's `envmap`), importance-sampled
/// by its pixels' luminance times sin(theta). Mitsuba's mapping: in the light's local
/// frame (+y up), a direction d is at u = atan2(d.x, -d.z) / (2 pi) (wrapped into
/// [0, 1)), v = acos(d.y) / pi, with (0, 0) the image's top-left corner. Radiance is
/// constant over each pixel, matching the sampling density exactly.
class EnvMapLight {
public:
    /// \param image Linear RGB radiance, at least 1 x 1.
    /// \param to_world Rotation of the map (the upper 3 x 3 of Mitsuba's to_world).
    EnvMapLight(Image image, const Eigen::Matrix3d& to_world, float scale);

    RGB radiance(const Vec3f& direction) const;
    /// A direction towards the environment and its solid-angle pdf (0 if none).
    Vec3f sample(Point2f u, float* pdf) const;
    float pdf(const Vec3f& direction) const;

private:
    Point2f to_uv(const Vec3f& world) const;
    Image m_image;
    Eigen::Matrix3f m_to_world, m_to_local;
    float m_scale;
    std::vector<float> m_row_cdf;     ///< height + 1 entries
    std::vector<float> m_column_cdf;  ///< per row, width + 1 entries
    std::vector<float> m_weight;      ///< per pixel, its sampling weight
    float m_total = 0;
};

/// The lights that are not shapes; area emitters are Shape::emitted.
using Light = std::variant<PointLight, DirectionalLight, ConstantLight, EnvMapLight>;

/// True for lights at infinity that a ray escaping the scene sees.
inline bool is_environment(const Light& l) {
    return std::holds_alternative<ConstantLight>(l)
           || std::holds_alternative<EnvMapLight>(l);
}

}  // namespace loom::render
