// The integrator (path) and the sensor's film (hdrfilm, with its pixel filter), sampler
// (independent) and field of view.

#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <system_error>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/io/scene/scene_properties.h>
#include <loom/io/scene/scene_sensor.h>
#include <loom/math/scalar.h>

namespace loom::io::plugins {

namespace {

/// Largest film side and sample count accepted.
constexpr int k_max_film_side = 16384;
constexpr int k_max_spp = 1 << 20;

/// rfilter `box` or `gaussian`.
render::PixelFilter pixel_filter(const SceneObject& rfilter) {
    if (rfilter.type != "box" && rfilter.type != "gaussian") unsupported_type(rfilter);
    rfilter.check_all_used();
    return rfilter.type == "box" ? render::PixelFilter::Box
                                 : render::PixelFilter::Gaussian;
}

/// \brief The field of view along the diagonal of a 36 x 24 mm film for a focal length
/// "<f>mm" (Mitsuba's focal_length, default 50mm).
double focal_length_fov(const SceneObject& sensor) {
    const std::string text = sensor.get_string("focal_length", "50mm");
    const std::string_view digits = std::string_view(text).substr(
        0, text.ends_with("mm") ? text.size() - 2 : text.size());
    double f = 0;
    const auto [end, ec] =
        std::from_chars(digits.data(), digits.data() + digits.size(), f);
    if (ec != std::errc() || end != digits.data() + digits.size() || !(f > 0))
        throw Error(fmt::format("focal_length '{}' of {} must be <x>mm with x > 0", text,
                                sensor.label()),
                    where_of(sensor, "focal_length"));
    return 2 * std::atan(std::sqrt(36.0 * 36.0 + 24.0 * 24.0) / (2 * f)) * 180 / Pi;
}

enum class FovAxis { X, Y, Diagonal };

/// Mitsuba's fov_axis (default x), with smaller and larger resolved by \p aspect.
FovAxis fov_axis(const SceneObject& sensor, double aspect) {
    const std::string axis =
        choice(sensor, "fov_axis", "x", {"x", "y", "diagonal", "smaller", "larger"});
    if (axis == "diagonal") return FovAxis::Diagonal;
    if (axis == "smaller") return aspect > 1 ? FovAxis::Y : FovAxis::X;
    if (axis == "larger") return aspect > 1 ? FovAxis::X : FovAxis::Y;
    return axis == "x" ? FovAxis::X : FovAxis::Y;
}

}  // namespace

void apply_integrator(const SceneObject& integrator, render::Scene& scene) {
    if (integrator.type != "path") unsupported_type(integrator);
    scene.max_depth = int_in(integrator, "max_depth", -1, -1, 1 << 20);
    scene.rr_depth = int_in(integrator, "rr_depth", 5, 1, 1 << 20);
    integrator.check_all_used();
}

void apply_film(const SceneObject* film, render::CameraDesc& camera) {
    camera.width = 768;
    camera.height = 576;
    camera.filter = render::PixelFilter::Gaussian;
    if (!film) return;
    if (film->type != "hdrfilm") unsupported_type(*film);
    camera.width = int_in(*film, "width", 768, 1, k_max_film_side);
    camera.height = int_in(*film, "height", 576, 1, k_max_film_side);
    // Accepted for compatibility: Loom writes the format its --out file names.
    choice(*film, "pixel_format", "rgb", {"rgb", "rgba"});
    choice(*film, "component_format", "float16", {"float16", "float32"});
    if (const ObjectPtr rfilter = single_child(*film, "rfilter"))
        camera.filter = pixel_filter(*rfilter);
    film->check_all_used();
}

void apply_sampler(const SceneObject* sampler, render::Scene& scene) {
    scene.spp = 4;
    scene.seed = 0;
    if (!sampler) return;
    if (sampler->type != "independent") unsupported_type(*sampler);
    scene.spp = int_in(*sampler, "sample_count", 4, 1, k_max_spp);
    scene.seed = std::uint64_t(int_in(*sampler, "seed", 0, 0, INT_MAX));
    sampler->check_all_used();
}

void apply_fov(const SceneObject& sensor, render::CameraDesc& camera) {
    const double aspect = double(camera.width) / double(camera.height);
    double fov = 0;
    FovAxis axis = FovAxis::Diagonal;
    if (has(sensor, "fov")) {
        if (has(sensor, "focal_length"))
            fail(sensor, "sensor 'perspective' takes fov or focal_length, not both");
        fov = sensor.get_float("fov");
        axis = fov_axis(sensor, aspect);
    } else {
        fov = focal_length_fov(sensor);
    }
    if (!(fov > 0 && fov < 180))
        throw Error(
            fmt::format("fov = {} of sensor 'perspective' is outside (0, 180)", fov),
            where_of(sensor, "fov"));
    if (axis == FovAxis::Diagonal) {
        const double width =
            2 * std::tan(fov * Pi / 360) / std::sqrt(1 + 1 / (aspect * aspect));
        fov = 2 * std::atan(width / 2) * 180 / Pi;
        axis = FovAxis::X;
    }
    camera.fov_deg = fov;
    camera.fov_along_x = axis == FovAxis::X;
}

}  // namespace loom::io::plugins
