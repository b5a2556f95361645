// The top-level emitters (lights): constant, envmap, point and directional.

#include <Eigen/Core>
#include <filesystem>

#include <loom/core/error.h>
#include <loom/io/formats/image_file.h>
#include <loom/io/scene/scene_lights.h>
#include <loom/io/scene/scene_properties.h>

namespace loom::io::plugins {

namespace {

/// `envmap`: an EXR (or PNG, PFM) map, scaled, rotated by to_world.
render::Light envmap_light(const SceneObject& e) {
    const std::filesystem::path path = existing_file(e);
    const Eigen::Matrix3d rotation = linear_part(to_world(e));
    if (!is_orthonormal(rotation))
        throw Error("to_world of emitter 'envmap' must be a rotation",
                    where_of(e, "to_world"));
    const float scale = float(float_at_least(e, "scale", 1, 0));
    return render::EnvMapLight(read_image(path), rotation, scale);
}

/// `point`: at position, or at the translation of to_world.
render::Light point_light(const SceneObject& e) {
    if (has(e, "position") && has(e, "to_world"))
        fail(e, "emitter 'point' takes position or to_world, not both");
    const Eigen::Vector3d position =
        has(e, "position") ? eigen(e.get_point("position"))
                           : Eigen::Vector3d(to_world(e).topRightCorner<3, 1>());
    return render::PointLight{to_point3f(position), e.get_rgb("intensity", RGB(1))};
}

/// `directional`: towards direction, or along to_world's +z (default +z).
render::Light directional_light(const SceneObject& e) {
    if (has(e, "direction") && has(e, "to_world"))
        fail(e, "emitter 'directional' takes direction or to_world, not both");
    Eigen::Vector3d d = linear_part(to_world(e)) * Eigen::Vector3d::UnitZ();
    if (has(e, "direction")) {
        const Vec3<double> v = e.get_vector("direction");
        d = {v.x, v.y, v.z};
    }
    if (!(d.norm() > 0))
        throw Error("the direction of emitter 'directional' is zero",
                    where_of(e, has(e, "direction") ? "direction" : "to_world"));
    d.normalize();
    return render::DirectionalLight{Vec3f(Float(d.x()), Float(d.y()), Float(d.z())),
                                    e.get_rgb("irradiance", RGB(1))};
}

}  // namespace

render::Light build_light(const SceneObject& e) {
    if (e.type == "constant") return render::ConstantLight{e.get_rgb("radiance", RGB(1))};
    if (e.type == "envmap") return envmap_light(e);
    if (e.type == "point") return point_light(e);
    if (e.type == "directional") return directional_light(e);
    if (e.type == "area") fail(e, "an area emitter must be nested in a shape");
    unsupported_type(e);
}

}  // namespace loom::io::plugins
