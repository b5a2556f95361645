// The building half of the scene loader: a parsed Mitsuba 3 scene (scene_xml.h) to the
// renderer's in-memory scene. SceneBuilder walks the scene and keeps the scene-wide
// bookkeeping; the scene_*.h builders handle each plugin category. docs/scenes.md lists
// what each supports, with its defaults and where Loom departs from Mitsuba 3.

#include <array>
#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <string_view>
#include <utility>
#include <variant>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <loom/core/error.h>
#include <loom/fiber/bcsdf.h>
#include <loom/io/scene/scene_bsdfs.h>
#include <loom/io/scene/scene_build.h>
#include <loom/io/scene/scene_fabric.h>
#include <loom/io/scene/scene_lights.h>
#include <loom/io/scene/scene_properties.h>
#include <loom/io/scene/scene_sensor.h>
#include <loom/io/scene/scene_shapes.h>
#include <loom/render/accel.h>
#include <loom/render/camera.h>

namespace loom::io::plugins {

namespace {

// ---------------------------------------------------------------------------------------
// The builder: scene-wide bookkeeping (materials shared by reference, the default bsdf)

class SceneBuilder {
public:
    render::Scene build(const SceneObject& root);

private:
    void add_sensor(const SceneObject& sensor);
    void add_shape(const SceneObject& shape);
    void push_shape(const SceneObject& shape, render::Shape built);
    void add_patch(const SceneObject& shape);
    void add_fabric_shape(const SceneObject& shape, const SceneObject& bsdf);
    int fabric(const SceneObject& bsdf, const TriangleMesh& mesh,
               const SceneObject& shape);
    int yarn_material(const SceneObject& fabric, const SceneObject* bsdf,
                      std::string_view role);
    void add_light(const SceneObject& emitter);
    int material(const SceneObject& bsdf);
    int default_material();
    int shape_material(const SceneObject& shape, const SceneObject* bsdf, bool curves);
    RGB area_radiance(const SceneObject& shape, bool mesh);

    render::Scene m_scene;
    std::map<const SceneObject*, int> m_material_of;
    /// Each `fabric` bsdf as read, before it is sized on a mesh.
    std::map<const SceneObject*, render::FabricDesc> m_fabric_of;
    std::vector<const SceneObject*> m_fabric_source;  ///< per Scene::fabrics entry
    std::optional<int> m_default_material;
};

render::Scene SceneBuilder::build(const SceneObject& root) {
    if (const ObjectPtr integrator = single_child(root, "integrator"))
        apply_integrator(*integrator, m_scene);
    const ObjectPtr sensor = single_child(root, "sensor");
    if (!sensor) fail(root, "the scene has no sensor; Loom needs a perspective sensor");
    add_sensor(*sensor);
    for (const ObjectPtr& shape : root.children_of("shape")) add_shape(*shape);
    for (const ObjectPtr& emitter : root.children_of("emitter")) add_light(*emitter);
    root.check_all_used();
    return std::move(m_scene);
}

void SceneBuilder::add_sensor(const SceneObject& sensor) {
    if (sensor.type != "perspective") unsupported_type(sensor);
    render::CameraDesc& camera = m_scene.camera;
    apply_film(single_child(sensor, "film").get(), camera);
    apply_fov(sensor, camera);
    camera.to_world = to_world(sensor);
    if (!is_orthonormal(linear_part(camera.to_world)))
        throw Error(
            "to_world of sensor 'perspective' must not scale or shear "
            "(Mitsuba's rule)",
            where_of(sensor, "to_world"));
    const bool near_clip = has(sensor, "near_clip"), far_clip = has(sensor, "far_clip");
    sensor.get_float("near_clip", 0.01);
    sensor.get_float("far_clip", 1e4);
    if (near_clip || far_clip)
        spdlog::warn(
            "{}: near_clip and far_clip are ignored (Loom's camera does not clip)",
            sensor.where.str());
    apply_sampler(single_child(sensor, "sampler").get(), m_scene);
    // The film and the fov are checked already; what the camera rejects now is in its
    // to_world (an origin out of range, a singular matrix).
    try {
        render::Camera{camera};
    } catch (const Error& e) {
        throw Error(e.message(), where_of(sensor, "to_world"));
    }
    sensor.check_all_used();
}

void SceneBuilder::add_shape(const SceneObject& shape) {
    if (shape.type == "patch") return add_patch(shape);
    const ObjectPtr bsdf = single_child(shape, "bsdf");
    if (bsdf && bsdf->type == "fabric") return add_fabric_shape(shape, *bsdf);
    Geometry geometry = build_geometry(shape);
    const bool curves = std::holds_alternative<CurveSet>(geometry);
    const int material = shape_material(shape, bsdf.get(), curves);
    const RGB emitted =
        area_radiance(shape, std::holds_alternative<TriangleMesh>(geometry));
    shape.check_all_used();
    push_shape(shape, render::Shape{std::move(geometry), material, emitted});
}

/// \brief Appends \p built, made from \p shape, once render::check_geometry has found
/// it traceable (its errors at the shape's to_world: a transform can carry coordinates
/// that were in range out of range).
void SceneBuilder::push_shape(const SceneObject& shape, render::Shape built) {
    render::check_geometry(built.geometry, where_of(shape, "to_world"));
    m_scene.shapes.push_back(std::move(built));
}

void SceneBuilder::add_patch(const SceneObject& shape) {
    std::array<CurveSet, 2> sets = patch_shape(shape);
    const std::array<ObjectPtr, 2> bsdfs = patch_bsdfs(shape);
    for (const ObjectPtr& bsdf : bsdfs)
        if (bsdf && bsdf->type == "fabric") fabric_needs_uvs(shape, *bsdf, false);
    std::array<int, 2> materials = {-1, -1};  // -1: the patch has no such yarns
    for (std::size_t role = 0; role < 2; ++role)
        if (!sets[role].points.empty())
            materials[role] = shape_material(shape, bsdfs[role].get(), true);
    area_radiance(shape, false);
    shape.check_all_used();
    if (materials[0] == materials[1]) {
        append_curves(sets[0], sets[1]);
        sets[1] = {};
    }
    for (std::size_t role = 0; role < 2; ++role)
        if (!sets[role].points.empty())
            push_shape(shape,
                       render::Shape{std::move(sets[role]), materials[role], RGB(0)});
}

/// \brief A shape whose bsdf is a `fabric`: a triangle mesh with UVs, not emitting. Its
/// own material is the warp's (the renderer shades it with the fabric's).
void SceneBuilder::add_fabric_shape(const SceneObject& shape, const SceneObject& bsdf) {
    Geometry geometry = build_geometry(shape);
    const auto* mesh = std::get_if<TriangleMesh>(&geometry);
    if (!mesh || mesh->uvs.size() != mesh->positions.size())
        fabric_needs_uvs(shape, bsdf, mesh != nullptr);
    if (const ObjectPtr emitter = single_child(shape, "emitter"))
        fail(*emitter, fmt::format("an area emitter on {} with bsdf 'fabric' is not "
                                   "supported (a fabric does not emit)",
                                   shape.label()));
    const int index = fabric(bsdf, *mesh, shape);
    shape.check_all_used();
    push_shape(shape, render::Shape{std::move(geometry),
                                    m_scene.fabrics[std::size_t(index)].warp_material,
                                    RGB(0), index});
}

/// \brief The index of the `fabric` \p bsdf on \p mesh (the geometry of \p shape) in
/// Scene::fabrics, built once per object (a `<ref>` shares it) and UV size: without
/// patch_u and patch_v, the patch lies on the mesh at its own size in mm (the scene's
/// unit), from the mesh's UV scale.
int SceneBuilder::fabric(const SceneObject& bsdf, const TriangleMesh& mesh,
                         const SceneObject& shape) {
    auto built = m_fabric_of.find(&bsdf);
    if (built == m_fabric_of.end()) {
        render::FabricDesc f = fabric_patch(bsdf);
        const std::array<ObjectPtr, 2> yarns = patch_bsdfs(bsdf);
        f.warp_material = yarn_material(bsdf, yarns[0].get(), "warp");
        f.weft_material = yarn_material(bsdf, yarns[1].get(), "weft");
        bsdf.check_all_used();
        built = m_fabric_of.emplace(&bsdf, std::move(f)).first;
    }
    render::FabricDesc f = built->second;
    if (f.patch_u == 0) {  // sized on the mesh
        const render::UvScale scale = render::uv_scale(mesh);
        if (scale.spread > 0.05)
            spdlog::warn(
                "{}: {}'s UVs stretch by up to {:.0f} %: the fabric's density "
                "varies as much over it",
                shape.where.str(), shape.label(), 100 * scale.spread);
        render::size_on(f, scale);
    }
    // Shapes of the same bsdf and UV size share one fabric (one stored patch).
    for (std::size_t i = 0; i < m_scene.fabrics.size(); ++i)
        if (m_fabric_source[i] == &bsdf && m_scene.fabrics[i].patch_u == f.patch_u
            && m_scene.fabrics[i].patch_v == f.patch_v)
            return int(i);
    m_scene.fabrics.push_back(std::move(f));
    m_fabric_source.push_back(&bsdf);
    return int(m_scene.fabrics.size()) - 1;
}

/// \brief The fiber material of the \p role ("warp" or "weft") yarns of the `fabric`
/// \p fabric from \p bsdf (null: none given).
int SceneBuilder::yarn_material(const SceneObject& fabric, const SceneObject* bsdf,
                                std::string_view role) {
    if (!bsdf)
        fail(fabric, fmt::format("{} has no bsdf for its {} yarns; nest a fiber bsdf "
                                 "({}) named '{}', or one unnamed for both",
                                 fabric.label(), role, fiber::model_names(), role));
    const int index = material(*bsdf);
    if (!is_fiber(m_scene.materials[std::size_t(index)]))
        fail(fabric, fmt::format("the {} yarns of {} need a fiber bsdf ({}), not {} ({})",
                                 role, fabric.label(), fiber::model_names(),
                                 bsdf->label(), bsdf->where.str()));
    return index;
}

void SceneBuilder::add_light(const SceneObject& emitter) {
    m_scene.lights.push_back(build_light(emitter));
    emitter.check_all_used();
}

/// The index of \p bsdf's material, built once per object (a `<ref>` shares it).
int SceneBuilder::material(const SceneObject& bsdf) {
    if (bsdf.type == "fabric")
        fail(bsdf,
             "bsdf 'fabric' cannot be nested in another bsdf; it must be the bsdf "
             "of a triangle-mesh shape with UVs");
    if (bsdf.type == "twosided") {
        const ObjectPtr inner = single_child(bsdf, "bsdf");
        if (!inner) fail(bsdf, "bsdf 'twosided' needs a nested bsdf");
        bsdf.check_all_used();
        return material(*inner);
    }
    if (auto it = m_material_of.find(&bsdf); it != m_material_of.end()) return it->second;
    m_scene.materials.push_back(build_bsdf(bsdf));
    bsdf.check_all_used();
    const int index = int(m_scene.materials.size()) - 1;
    m_material_of[&bsdf] = index;
    return index;
}

/// Mitsuba's bsdf for a shape without one: diffuse with reflectance 0.5.
int SceneBuilder::default_material() {
    if (!m_default_material) {
        m_scene.materials.push_back(render::Diffuse{RGB(0.5f)});
        m_default_material = int(m_scene.materials.size()) - 1;
    }
    return *m_default_material;
}

/// \brief The material of \p shape from \p bsdf (null: the default), which must be a
/// fiber bsdf for \p curves and a surface bsdf otherwise.
int SceneBuilder::shape_material(const SceneObject& shape, const SceneObject* bsdf,
                                 bool curves) {
    if (!bsdf && curves)
        fail(shape, fmt::format("{} has no bsdf; curve shapes need a fiber bsdf ({})",
                                shape.label(), fiber::model_names()));
    const int index = bsdf ? material(*bsdf) : default_material();
    if (is_fiber(m_scene.materials[std::size_t(index)]) == curves) return index;
    if (curves)
        fail(shape, fmt::format("{} needs a fiber bsdf ({}), not {} ({})", shape.label(),
                                fiber::model_names(), bsdf->label(), bsdf->where.str()));
    fail(shape, fmt::format("{} is a surface; the fiber {} ({}) goes on curve shapes "
                            "(bsplinecurve, linearcurve, hair, patch)",
                            shape.label(), bsdf->label(), bsdf->where.str()));
}

/// \brief The radiance of \p shape's nested `area` emitter (black without one); only a
/// triangle \p mesh may emit.
RGB SceneBuilder::area_radiance(const SceneObject& shape, bool mesh) {
    const ObjectPtr emitter = single_child(shape, "emitter");
    if (!emitter) return RGB(0);
    if (emitter->type != "area")
        fail(*emitter, fmt::format("{} cannot be nested in a shape; only 'area' can",
                                   emitter->label()));
    if (!mesh)
        fail(*emitter, fmt::format("area emitters need a triangle mesh (obj, ply, "
                                   "rectangle, cylinder), not {}",
                                   shape.label()));
    const RGB radiance = emitter->get_rgb("radiance", RGB(1));
    emitter->check_all_used();
    return radiance;
}

}  // namespace

}  // namespace loom::io::plugins

namespace loom::io {

render::Scene build_scene(const SceneObject& root) {
    return plugins::SceneBuilder().build(root);
}

render::Scene load_scene(const std::filesystem::path& path, const SceneDefines& defines) {
    return build_scene(*parse_scene_file(path, defines));
}

}  // namespace loom::io
