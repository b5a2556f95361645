#include <Eigen/Geometry>
#include <numbers>

#include <loom/predict/cloth_cylinder.h>
#include <loom/render/camera.h>
#include <loom/render/mesh_primitives.h>

namespace loom::predict {

namespace {

/// \p a as the linear part of an affine map.
Eigen::Matrix4d affine(const Eigen::Matrix3d& a) {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.block<3, 3>(0, 0) = a;
    return m;
}

/// The rotation by \p degrees about the unit axis \p axis (right-handed).
Eigen::Matrix4d rotation(const Eigen::Vector3d& axis, double degrees) {
    return affine(
        Eigen::AngleAxisd(degrees * std::numbers::pi / 180, axis).toRotationMatrix());
}

/// \brief The light's to_world, composed as a scene file's `<transform>` is (each
/// operation left-multiplied onto the ones before), so that it is the same bits.
Eigen::Matrix4d light_to_world(const ClothCylinder& c) {
    Eigen::Matrix4d m = affine(Eigen::Vector3d::Constant(c.light_scale).asDiagonal());
    m = Eigen::Matrix4d(rotation(Eigen::Vector3d::UnitX(), c.light_tilt_deg) * m);
    m = Eigen::Matrix4d(rotation(Eigen::Vector3d::UnitZ(), c.light_turn_deg) * m);
    Eigen::Matrix4d translate = Eigen::Matrix4d::Identity();
    translate.block<3, 1>(0, 3) = c.light_position;
    return translate * m;
}

/// The cylinder's open tube, or the flat swatch, in the scene.
render::TriangleMesh cloth_tube(const ClothCylinder& c) {
    if (c.flat) {
        // unit_rectangle's normal +z turned to -y (towards the camera), u along x, v
        // along z.
        render::TriangleMesh swatch = render::unit_rectangle();
        Eigen::Matrix4d m =
            affine(Eigen::Vector3d(c.radius, c.height / 2, 1).asDiagonal());
        m = Eigen::Matrix4d(rotation(Eigen::Vector3d::UnitX(), 90) * m);
        render::transform_mesh(m, swatch);
        return swatch;
    }
    render::TriangleMesh tube = render::unit_tube();
    render::transform_mesh(
        render::cylinder_frame({0, 0, -c.height / 2}, {0, 0, c.height / 2}, c.radius),
        tube);
    return tube;
}

}  // namespace

render::FabricDesc cylinder_fabric(const ClothCylinder& cylinder,
                                   const yarn::Patch& patch,
                                   const std::vector<yarn::PliedYarn>& plies) {
    render::FabricDesc f = render::fabric_from_patch(patch, plies);
    render::size_on(f, render::uv_scale(cloth_tube(cylinder)));
    return f;
}

render::Scene cloth_scene(const ClothCylinder& c, render::FabricDesc fabric,
                          const render::Material& warp, const render::Material& weft) {
    render::Scene s;
    s.max_depth = c.max_depth;
    s.spp = c.spp;
    s.camera.width = s.camera.height = c.res;
    s.camera.fov_deg = c.fov_deg;
    s.camera.fov_along_x = true;
    s.camera.to_world = render::look_at(c.eye, c.target, c.up);
    s.materials = {render::Diffuse{RGB(0.5f)}, warp, weft};
    // The light: a rectangle of Mitsuba's default bsdf.
    render::TriangleMesh light = render::unit_rectangle();
    render::transform_mesh(light_to_world(c), light);
    s.shapes.push_back({std::move(light), 0, RGB(c.light_radiance)});
    // The cloth: the cylinder carrying the fabric (its own material the warp's).
    render::TriangleMesh tube = cloth_tube(c);
    fabric.warp_material = 1;
    fabric.weft_material = 2;
    s.fabrics.push_back(std::move(fabric));
    s.shapes.push_back({std::move(tube), 1, RGB(0), 0});
    s.lights.push_back(render::ConstantLight{RGB(c.sky_radiance)});
    return s;
}

}  // namespace loom::predict
