// The building half of the scene loader: a parsed Mitsuba 3 scene (scene_xml.h) to the
// renderer's in-memory scene. One function per plugin category; docs/scenes.md lists what
// each supports, with its defaults and where Loom departs from Mitsuba 3.

#include <Eigen/Dense>
#include <array>
#include <charconv>
#include <climits>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <loom/core/error.h>
#include <loom/fiber/chiang.h>
#include <loom/fiber/thread.h>
#include <loom/io/curve_file.h>
#include <loom/io/fit_json.h>
#include <loom/io/image_file.h>
#include <loom/io/json_read.h>
#include <loom/io/mesh_file.h>
#include <loom/io/scene_build.h>
#include <loom/io/text_scan.h>
#include <loom/math/frame.h>

namespace loom::io {

namespace {

using ObjectPtr = std::shared_ptr<const SceneObject>;
using render::CurveSet;
using render::TriangleMesh;
using Geometry = decltype(render::Shape::geometry);
using detail::lower;

/// Segments around and along the tessellated `cylinder`.
constexpr int k_cylinder_sides = 256;
constexpr int k_cylinder_rings = 4;
/// Largest film side, sample count and patch tile count (tiles_x * tiles_y) accepted.
constexpr int k_max_film_side = 16384;
constexpr int k_max_spp = 1 << 20;
constexpr int k_max_tiles = 4096;

// ---------------------------------------------------------------------------------------
// Small helpers

/// Throws Error(what) at \p obj's file:line.
[[noreturn]] void fail(const SceneObject& obj, const std::string& what) {
    throw Error(what, obj.where.str());
}

/// "unsupported <category> type '<type>'" at \p obj's file:line.
[[noreturn]] void unsupported_type(const SceneObject& obj) {
    fail(obj, fmt::format("unsupported {} type '{}'", obj.category, obj.type));
}

/// The file:line of \p obj's property \p name, or of \p obj when it has none.
std::string where_of(const SceneObject& obj, std::string_view name) {
    const Property* p = obj.find(name);
    return p ? p->where.str() : obj.where.str();
}

/// True if \p obj has the property \p name (marking it used: the caller reads it next).
bool has(const SceneObject& obj, std::string_view name) {
    return obj.find(name) != nullptr;
}

/// \brief The string property \p name in lower case, which must be one of \p allowed
/// (\p fallback, one of them, when absent).
std::string choice(const SceneObject& obj, std::string_view name, std::string fallback,
                   std::initializer_list<std::string_view> allowed) {
    const std::string value = lower(obj.get_string(name, std::move(fallback)));
    for (std::string_view a : allowed)
        if (value == a) return value;
    throw Error(fmt::format("{} '{}' of {} is not supported; expected one of {}", name,
                            value, obj.label(), fmt::join(allowed, ", ")),
                where_of(obj, name));
}

/// \brief The one child of \p category of \p obj, or nullptr if none; a second one is
/// an Error at its file:line.
ObjectPtr single_child(const SceneObject& obj, std::string_view category) {
    const std::vector<ObjectPtr> children = obj.children_of(category);
    if (children.size() > 1)
        fail(*children[1], fmt::format("more than one {} inside {}; Loom takes one",
                                       category, obj.label()));
    return children.empty() ? nullptr : children.front();
}

/// \brief The integer property \p name, checked to lie in [lo, hi].
int int_in(const SceneObject& obj, std::string_view name, int fallback, int lo, int hi) {
    const int value = obj.get_int(name, fallback);
    if (value < lo || value > hi)
        throw Error(fmt::format("{} = {} of {} is outside [{}, {}]", name, value,
                                obj.label(), lo, hi),
                    where_of(obj, name));
    return value;
}

/// \brief The float property \p name, checked to be finite and at least \p lo.
double float_at_least(const SceneObject& obj, std::string_view name, double fallback,
                      double lo) {
    const double value = obj.get_float(name, fallback);
    if (!(std::isfinite(value) && value >= lo))
        throw Error(fmt::format("{} = {} of {} must be finite and >= {}", name, value,
                                obj.label(), lo),
                    where_of(obj, name));
    return value;
}

/// \brief The float property \p name, checked to be finite and positive (required when
/// \p fallback is empty).
double positive_float(const SceneObject& obj, std::string_view name,
                      std::optional<double> fallback = {}) {
    const double value = obj.get_float(name, fallback);
    if (!(std::isfinite(value) && value > 0))
        throw Error(
            fmt::format("{} = {} of {} must be finite and > 0", name, value, obj.label()),
            where_of(obj, name));
    return value;
}

/// \brief The resolved `filename` of \p obj, which must name an existing file (so that
/// a missing file is reported at the scene's file:line, not only by the reader).
std::filesystem::path existing_file(const SceneObject& obj) {
    const std::filesystem::path path = obj.get_string("filename");
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        throw Error(fmt::format("cannot find the file '{}' (filename of {})",
                                path.string(), obj.label()),
                    where_of(obj, "filename"));
    return path;
}

/// \brief Runs \p build (a scattering model's constructor); an Error it throws for a
/// parameter out of range is rethrown at \p obj's file:line, followed by \p hint.
template <typename F>
auto checked(const SceneObject& obj, F build, std::string_view hint = {})
    -> decltype(build()) {
    try {
        return build();
    } catch (const Error& e) {
        fail(obj, fmt::format("{}: {}{}", obj.label(), e.message(), hint));
    }
}

// ---------------------------------------------------------------------------------------
// Transforms (column vectors: a local point p maps to M (p, 1))

/// \p p as an Eigen vector.
Eigen::Vector3d eigen(const Point3<double>& p) {
    return {p.x, p.y, p.z};
}

/// The 3 x 3 linear part of \p m.
Eigen::Matrix3d linear_part(const Matrix4& m) {
    return m.topLeftCorner<3, 3>();
}

/// \p m applied to the point \p p.
Eigen::Vector3d transform_point(const Matrix4& m, const Eigen::Vector3d& p) {
    return linear_part(m) * p + m.topRightCorner<3, 1>();
}

/// \p p in the renderer's single precision.
Point3<float> to_point3f(const Eigen::Vector3d& p) {
    return {float(p.x()), float(p.y()), float(p.z())};
}

/// True if R R^T = I: a rotation, possibly with a reflection.
bool is_orthonormal(const Eigen::Matrix3d& r) {
    return (r * r.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-4;
}

/// The to_world of \p obj (identity when absent).
Matrix4 to_world(const SceneObject& obj) {
    return obj.get_transform("to_world", Matrix4::Identity());
}

/// \brief cbrt(|det|) of the linear part of \p m: the scale of a similarity, the mean
/// scale of any other map. A singular \p m is an Error at \p obj.
double uniform_scale(const SceneObject& obj, const Matrix4& m) {
    const double det = linear_part(m).determinant();
    if (!(std::abs(det) > 0 && std::isfinite(det)))
        throw Error(fmt::format("to_world of {} is singular", obj.label()),
                    where_of(obj, "to_world"));
    return std::cbrt(std::abs(det));
}

// ---------------------------------------------------------------------------------------
// Materials (bsdf)

/// Mitsuba 3's named indices of refraction (include/mitsuba/render/ior.h, after Hecht,
/// Optics), plus polycarbonate from Mitsuba 0.6's table.
constexpr std::array<std::pair<std::string_view, double>, 24> k_named_iors = {{
    {"vacuum", 1.0},      {"helium", 1.000036},        {"hydrogen", 1.000132},
    {"air", 1.000277},    {"carbon dioxide", 1.00045}, {"water", 1.3330},
    {"acetone", 1.36},    {"ethanol", 1.361},          {"carbon tetrachloride", 1.461},
    {"glycerol", 1.4729}, {"benzene", 1.501},          {"silicone oil", 1.52045},
    {"bromine", 1.661},   {"water ice", 1.31},         {"fused quartz", 1.458},
    {"pyrex", 1.470},     {"acrylic glass", 1.49},     {"polypropylene", 1.49},
    {"bk7", 1.5046},      {"sodium chloride", 1.544},  {"amber", 1.55},
    {"pet", 1.5750},      {"diamond", 2.419},          {"polycarbonate", 1.58},
}};

/// The index of refraction of the material \p name (lower case), if known.
std::optional<double> named_ior(std::string_view name) {
    for (const auto& [n, value] : k_named_iors)
        if (n == name) return value;
    return std::nullopt;
}

/// \brief An index of refraction given as a number or by name (any letter case), as
/// Mitsuba's int_ior / ext_ior; \p fallback names the default.
double ior(const SceneObject& bsdf, std::string_view name, std::string_view fallback) {
    const Property* p = bsdf.find(name);
    if (!p) return *named_ior(fallback);
    const auto* text = std::get_if<std::string>(&p->value);
    if (!text) return positive_float(bsdf, name, 0);
    if (std::optional<double> value = named_ior(lower(*text))) return *value;
    std::vector<std::string_view> names;
    for (const auto& entry : k_named_iors) names.push_back(entry.first);
    throw Error(fmt::format("unknown {} '{}' of {}; known materials: {}", name, *text,
                            bsdf.label(), fmt::join(names, ", ")),
                p->where.str());
}

/// \brief Reads the optional factor \p name, which Loom supports only at its default 1.
void require_unit_factor(const SceneObject& bsdf, std::string_view name) {
    if (bsdf.get_rgb(name, RGB(1)) != RGB(1))
        throw Error(fmt::format("{} of {} must be 1 (Loom does not scale it)", name,
                                bsdf.label()),
                    where_of(bsdf, name));
}

/// `diffuse`: reflectance, default 0.5.
render::Material diffuse_bsdf(const SceneObject& bsdf) {
    return render::Diffuse{bsdf.get_rgb("reflectance", RGB(0.5f))};
}

/// `dielectric`: eta = int_ior / ext_ior (default bk7 in air).
render::Material dielectric_bsdf(const SceneObject& bsdf) {
    const double eta = ior(bsdf, "int_ior", "bk7") / ior(bsdf, "ext_ior", "air");
    require_unit_factor(bsdf, "specular_reflectance");
    require_unit_factor(bsdf, "specular_transmittance");
    return render::Dielectric{float(eta)};
}

/// The GGX roughness of a `roughconductor` (Mitsuba's default distribution, Beckmann,
/// is not implemented, so it must be asked for as ggx).
float rough_conductor_alpha(const SceneObject& bsdf) {
    if (!has(bsdf, "distribution"))
        fail(bsdf, fmt::format("{}: Loom implements distribution 'ggx' only and "
                               "Mitsuba's default is 'beckmann'; add <string "
                               "name=\"distribution\" value=\"ggx\"/>",
                               bsdf.label()));
    choice(bsdf, "distribution", "ggx", {"ggx"});
    bsdf.get_bool("sample_visible", true);  // Loom always samples visible normals
    return float(float_at_least(bsdf, "alpha", 0.1, 0));
}

/// `conductor` and `roughconductor`: material "none" (a perfect reflector) or eta, k.
render::Material conductor_bsdf(const SceneObject& bsdf) {
    const std::string material = bsdf.get_string("material", "none");
    if (material != "none")
        throw Error(fmt::format("named conductor material '{}' of {} is not supported; "
                                "give eta and k as rgb values",
                                material, bsdf.label()),
                    where_of(bsdf, "material"));
    render::Conductor c;
    c.eta = bsdf.get_rgb("eta", RGB(0));
    c.k = bsdf.get_rgb("k", RGB(1));
    c.specular = bsdf.get_rgb("specular_reflectance", RGB(1));
    if (bsdf.type == "roughconductor") c.alpha = rough_conductor_alpha(bsdf);
    return c;
}

/// \brief The absorption of a `hair` bsdf: `sigma_a` (times `scale`), the melanin
/// concentrations (Mitsuba's default 1.3 and 0.2), or Loom's `reflectance`.
RGB hair_absorption(const SceneObject& bsdf, Float beta_n) {
    const bool sigma_a = has(bsdf, "sigma_a");
    const bool eumelanin = has(bsdf, "eumelanin"), pheomelanin = has(bsdf, "pheomelanin");
    const bool color = has(bsdf, "reflectance");
    if (int(sigma_a) + int(eumelanin || pheomelanin) + int(color) > 1)
        fail(bsdf, fmt::format("{}: give the absorption one way: sigma_a, "
                               "eumelanin/pheomelanin or reflectance",
                               bsdf.label()));
    if (sigma_a)
        return bsdf.get_rgb("sigma_a") * Float(float_at_least(bsdf, "scale", 1, 0));
    if (color) {
        const RGB reflectance = bsdf.get_rgb("reflectance");
        return checked(bsdf,
                       [&] { return fiber::sigma_a_from_color(reflectance, beta_n); });
    }
    const Float eu = Float(bsdf.get_float("eumelanin", 1.3));
    const Float pheo = Float(bsdf.get_float("pheomelanin", 0.2));
    return checked(bsdf, [&] { return fiber::sigma_a_from_melanin(eu, pheo); });
}

/// Mitsuba's `hair` (Chiang et al. 2016).
render::Material hair_bsdf(const SceneObject& bsdf) {
    fiber::ChiangParams<Float, 3> p;
    p.beta_m = Float(bsdf.get_float("longitudinal_roughness", 0.3));
    p.beta_n = Float(bsdf.get_float("azimuthal_roughness", 0.3));
    p.alpha = Float(bsdf.get_float("scale_tilt", 2));
    p.eta = Float(ior(bsdf, "int_ior", "amber") / ior(bsdf, "ext_ior", "air"));
    p.sigma_a = hair_absorption(bsdf, p.beta_n);
    return checked(
        bsdf, [&] { return render::FiberMaterial{fiber::ChiangBcsdf<Float, 3>(p)}; },
        " (beta_m is longitudinal_roughness, beta_n azimuthal_roughness, alpha "
        "scale_tilt, eta int_ior / ext_ior)");
}

/// Loom's `thread`: a loom.thread/1 file, optionally with its sigma_a replaced and its
/// longitudinal roughnesses scaled by alpha_scale.
render::Material thread_bsdf(const SceneObject& bsdf) {
    fiber::ThreadParams<double, 3> p = read_thread_file(existing_file(bsdf));
    if (has(bsdf, "sigma_a")) {
        const RGB sigma_a = bsdf.get_rgb("sigma_a");
        for (int i = 0; i < 3; ++i) p.sigma_a[i] = double(sigma_a[i]);
    }
    // alpha_scale multiplies the three longitudinal roughnesses (supplement Fig. 12's
    // sweep); the model then checks that they stay in [0.01, 1].
    const double alpha_scale = bsdf.get_float("alpha_scale", 1.0);
    for (double& a : p.beta_m) a *= alpha_scale;
    return checked(bsdf, [&] {
        return render::FiberMaterial{
            fiber::ThreadBcsdf<Float, 3>(fiber::cast_params<Float>(p))};
    });
}

/// Every bsdf type but `twosided` (which SceneBuilder unwraps).
render::Material build_bsdf(const SceneObject& bsdf) {
    if (bsdf.type == "diffuse") return diffuse_bsdf(bsdf);
    if (bsdf.type == "dielectric") return dielectric_bsdf(bsdf);
    if (bsdf.type == "conductor" || bsdf.type == "roughconductor")
        return conductor_bsdf(bsdf);
    if (bsdf.type == "hair") return hair_bsdf(bsdf);
    if (bsdf.type == "thread") return thread_bsdf(bsdf);
    unsupported_type(bsdf);
}

/// True for the fiber models, which only curve shapes can carry.
bool is_fiber(const render::Material& m) {
    return std::holds_alternative<render::FiberMaterial>(m);
}

// ---------------------------------------------------------------------------------------
// Lights (emitter)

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

/// A top-level emitter: constant, envmap, point or directional.
render::Light build_light(const SceneObject& e) {
    if (e.type == "constant") return render::ConstantLight{e.get_rgb("radiance", RGB(1))};
    if (e.type == "envmap") return envmap_light(e);
    if (e.type == "point") return point_light(e);
    if (e.type == "directional") return directional_light(e);
    if (e.type == "area") fail(e, "an area emitter must be nested in a shape");
    unsupported_type(e);
}

// ---------------------------------------------------------------------------------------
// Triangle meshes: obj, ply, rectangle, cylinder

/// \brief Maps \p mesh by \p m: positions as points, normals by the inverse transpose
/// (renormalised).
void transform_mesh(const SceneObject& obj, const Matrix4& m, TriangleMesh& mesh) {
    uniform_scale(obj, m);  // rejects a singular m
    const Eigen::Matrix3d normal_matrix = linear_part(m).inverse().transpose();
    for (Point3<float>& p : mesh.positions)
        p = to_point3f(transform_point(m, Eigen::Vector3d(p.x, p.y, p.z)));
    for (Normal3<float>& n : mesh.normals) {
        const Eigen::Vector3d t =
            (normal_matrix * Eigen::Vector3d(n.x, n.y, n.z)).normalized();
        n = {float(t.x()), float(t.y()), float(t.z())};
    }
}

/// \brief Per-vertex normals as the angle-weighted mean of the faces' normals (what
/// Mitsuba computes for a mesh file without normals).
void add_vertex_normals(TriangleMesh& mesh) {
    std::vector<Eigen::Vector3d> sum(mesh.positions.size(), Eigen::Vector3d::Zero());
    auto position = [&](std::uint32_t i) {
        const Point3<float>& p = mesh.positions[i];
        return Eigen::Vector3d(p.x, p.y, p.z);
    };
    for (const auto& tri : mesh.triangles) {
        const std::array<Eigen::Vector3d, 3> p = {position(tri[0]), position(tri[1]),
                                                  position(tri[2])};
        const Eigen::Vector3d n = (p[1] - p[0]).cross(p[2] - p[0]);
        if (!(n.norm() > 0)) continue;
        for (int k = 0; k < 3; ++k) {
            const Eigen::Vector3d e1 = p[(k + 1) % 3] - p[k], e2 = p[(k + 2) % 3] - p[k];
            const double angle = std::atan2(e1.cross(e2).norm(), e1.dot(e2));
            sum[tri[std::size_t(k)]] += angle * n.normalized();
        }
    }
    mesh.normals.clear();
    for (const Eigen::Vector3d& s : sum) {
        const Eigen::Vector3d n =
            s.norm() > 0 ? s.normalized() : Eigen::Vector3d::UnitZ();
        mesh.normals.emplace_back(float(n.x()), float(n.y()), float(n.z()));
    }
}

/// Reverses every triangle's winding and negates the normals (`flip_normals`).
void flip_mesh(TriangleMesh& mesh) {
    for (auto& tri : mesh.triangles) std::swap(tri[1], tri[2]);
    for (Normal3<float>& n : mesh.normals) n = -n;
}

/// `obj` and `ply`.
TriangleMesh mesh_file_shape(const SceneObject& s) {
    TriangleMesh mesh = read_mesh_file(existing_file(s));
    if (s.type == "obj" && s.get_bool("flip_tex_coords", true))
        for (Point2<float>& uv : mesh.uvs) uv.y = 1 - uv.y;
    const bool face_normals = s.get_bool("face_normals", false);
    if (face_normals) mesh.normals.clear();
    transform_mesh(s, to_world(s), mesh);
    if (!face_normals && mesh.normals.empty()) add_vertex_normals(mesh);
    if (s.get_bool("flip_normals", false)) flip_mesh(mesh);
    return mesh;
}

/// `rectangle`: the square [-1, 1]^2 at z = 0, normal +z, uv in [0, 1]^2.
TriangleMesh rectangle_shape(const SceneObject& s) {
    TriangleMesh mesh;
    mesh.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
    mesh.normals.assign(4, Normal3<float>(0, 0, 1));
    mesh.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
    transform_mesh(s, to_world(s), mesh);
    if (s.get_bool("flip_normals", false)) flip_mesh(mesh);
    return mesh;
}

/// \brief The open unit tube x^2 + y^2 = 1, z in [0, 1], with outward normals and uv =
/// (angle / 2 pi, z); the seam's vertices are doubled so that u runs 0 to 1.
TriangleMesh unit_tube() {
    TriangleMesh mesh;
    const int columns = k_cylinder_sides + 1;
    for (int k = 0; k <= k_cylinder_rings; ++k)
        for (int i = 0; i < columns; ++i) {
            const double phi = 2 * Pi * double(i % k_cylinder_sides) / k_cylinder_sides;
            const float c = float(std::cos(phi)), s = float(std::sin(phi));
            const float z = float(k) / float(k_cylinder_rings);
            mesh.positions.emplace_back(c, s, z);
            mesh.normals.emplace_back(c, s, 0.0f);
            mesh.uvs.push_back({float(i) / float(k_cylinder_sides), z});
        }
    auto index = [&](int i, int k) { return std::uint32_t(k * columns + i); };
    for (int k = 0; k < k_cylinder_rings; ++k)
        for (int i = 0; i < k_cylinder_sides; ++i) {
            const std::uint32_t a = index(i, k), b = index(i + 1, k), c = index(i, k + 1),
                                d = index(i + 1, k + 1);
            mesh.triangles.push_back({a, b, c});
            mesh.triangles.push_back({b, d, c});
        }
    return mesh;
}

/// \brief `cylinder`: Mitsuba's open tube from p0 to p1 (local frame: translate(p0) *
/// to_frame(Frame(d)) * scale(r, r, |d|), Duff et al.'s basis), tessellated.
TriangleMesh cylinder_shape(const SceneObject& s) {
    const Eigen::Vector3d p0 = eigen(s.get_point("p0", Point3<double>(0, 0, 0)));
    const Eigen::Vector3d p1 = eigen(s.get_point("p1", Point3<double>(0, 0, 1)));
    const double radius = positive_float(s, "radius", 1);
    const Eigen::Vector3d d = p1 - p0;
    if (!(d.norm() > 0)) fail(s, "p0 and p1 of shape 'cylinder' coincide");
    const Eigen::Vector3d axis = d.normalized();
    const Frame<double> f = Frame<double>::from_z({axis.x(), axis.y(), axis.z()});
    Matrix4 local = Matrix4::Identity();
    local.block<3, 1>(0, 0) = radius * Eigen::Vector3d(f.x.x, f.x.y, f.x.z);
    local.block<3, 1>(0, 1) = radius * Eigen::Vector3d(f.y.x, f.y.y, f.y.z);
    local.block<3, 1>(0, 2) = d;
    local.block<3, 1>(0, 3) = p0;
    TriangleMesh mesh = unit_tube();
    transform_mesh(s, to_world(s) * local, mesh);
    if (s.get_bool("flip_normals", false)) flip_mesh(mesh);
    return mesh;
}

/// `sphere`: exact; to_world may translate, rotate and scale uniformly.
render::Sphere sphere_shape(const SceneObject& s) {
    const Eigen::Vector3d center = eigen(s.get_point("center", Point3<double>(0, 0, 0)));
    const double radius = positive_float(s, "radius", 1);
    const Matrix4 m = to_world(s);
    const double scale = uniform_scale(s, m);
    if (!is_orthonormal(linear_part(m) / scale))
        throw Error(
            "to_world of shape 'sphere' may only translate, rotate and scale "
            "uniformly",
            where_of(s, "to_world"));
    return render::Sphere{to_point3f(transform_point(m, center)), float(radius * scale)};
}

// ---------------------------------------------------------------------------------------
// Curves: bsplinecurve, linearcurve, hair, patch

/// \brief Maps the control points by \p m and scales the radii by its uniform scale.
void transform_curves(const SceneObject& obj, const Matrix4& m, CurveSet& curves) {
    const float scale = float(uniform_scale(obj, m));
    for (Point3<float>& p : curves.points)
        p = to_point3f(transform_point(m, Eigen::Vector3d(p.x, p.y, p.z)));
    for (float& r : curves.radii) r *= scale;
}

/// `bsplinecurve` and `linearcurve`: Mitsuba's curve text.
CurveSet curve_file_shape(const SceneObject& s) {
    const render::CurveBasis basis = s.type == "bsplinecurve"
                                         ? render::CurveBasis::Bspline
                                         : render::CurveBasis::Linear;
    CurveSet curves = read_curve_file(existing_file(s), basis);
    transform_curves(s, to_world(s), curves);
    return curves;
}

/// Loom's `hair`: Cem Yuksel's .hair file as linear curves.
CurveSet hair_file_shape(const SceneObject& s) {
    std::optional<float> radius;
    if (has(s, "radius")) radius = float(positive_float(s, "radius", 0));
    CurveSet curves = read_hair_file(existing_file(s), radius);
    transform_curves(s, to_world(s), curves);
    return curves;
}

/// One ply of a loom.patch/1 file.
struct PatchPly {
    bool warp = true;
    double radius = 0;
    std::vector<std::array<double, 3>> control;
};

/// What the `patch` shape reads from a loom.patch/1 file.
struct PatchFile {
    Eigen::Vector3d a, b;  ///< lattice vectors
    std::vector<PatchPly> plies;
};

/// The lattice vector \p key ("a" or "b") of a patch file.
Eigen::Vector3d lattice_vector(const nlohmann::json& lattice, const char* key,
                               const std::string& where) {
    const auto v = field<std::array<double, 3>>(lattice, key, where);
    return {v[0], v[1], v[2]};
}

/// The plies of yarn \p i (document \p yarn) of the patch file \p file.
void read_patch_yarn(const nlohmann::json& yarn, std::size_t i, const std::string& file,
                     PatchFile& out) {
    const std::string where = fmt::format("{}: yarns[{}]", file, i);
    const std::string role = field<std::string>(yarn, "role", where);
    require(role == "warp" || role == "weft",
            fmt::format("role '{}' must be warp or weft", role), where);
    const auto plies = field<std::vector<nlohmann::json>>(yarn, "plies", where);
    for (std::size_t j = 0; j < plies.size(); ++j) {
        const std::string at = fmt::format("{}.plies[{}]", where, j);
        PatchPly ply{
            role == "warp", field<double>(plies[j], "radius", at),
            field<std::vector<std::array<double, 3>>>(plies[j], "control_points", at)};
        require(ply.radius > 0 && std::isfinite(ply.radius),
                fmt::format("radius {} must be > 0", ply.radius), at);
        require(ply.control.size() >= 4, "a ply needs at least 4 control points", at);
        out.plies.push_back(std::move(ply));
    }
}

/// Reads the lattice and the plies of a loom.patch/1 file.
PatchFile read_patch_file(const std::filesystem::path& path) {
    const std::string file = path.string();
    const nlohmann::json doc = read_json_document(path, {"loom.patch/1"});
    const auto lattice = field<nlohmann::json>(doc, "lattice", file);
    PatchFile patch{lattice_vector(lattice, "a", file + ": lattice"),
                    lattice_vector(lattice, "b", file + ": lattice"),
                    {}};
    const auto yarns = field<std::vector<nlohmann::json>>(doc, "yarns", file);
    for (std::size_t i = 0; i < yarns.size(); ++i)
        read_patch_yarn(yarns[i], i, file, patch);
    require(!patch.plies.empty(), "the patch has no plies", file);
    return patch;
}

/// \brief Loom's `patch`: every ply as a uniform B-spline, the patch repeated tiles_x x
/// tiles_y times by its lattice vectors, then mapped by to_world. Index 0 holds the
/// warp plies, 1 the weft plies.
std::array<CurveSet, 2> patch_shape(const SceneObject& s) {
    const int tiles_x = int_in(s, "tiles_x", 1, 1, k_max_tiles);
    const int tiles_y = int_in(s, "tiles_y", 1, 1, k_max_tiles);
    if (tiles_x * tiles_y > k_max_tiles)
        fail(s, fmt::format("tiles_x * tiles_y = {} of shape 'patch' exceeds {}",
                            tiles_x * tiles_y, k_max_tiles));
    const PatchFile patch = read_patch_file(existing_file(s));
    std::array<CurveSet, 2> sets;
    for (int ty = 0; ty < tiles_y; ++ty)
        for (int tx = 0; tx < tiles_x; ++tx) {
            const Eigen::Vector3d offset = double(tx) * patch.a + double(ty) * patch.b;
            for (const PatchPly& ply : patch.plies) {
                CurveSet& c = sets[ply.warp ? 0 : 1];
                c.strand_begin.push_back(std::uint32_t(c.points.size()));
                for (const auto& q : ply.control) {
                    c.points.push_back(
                        to_point3f(Eigen::Vector3d(q[0], q[1], q[2]) + offset));
                    c.radii.push_back(float(ply.radius));
                }
            }
        }
    const Matrix4 m = to_world(s);
    for (CurveSet& c : sets) transform_curves(s, m, c);
    return sets;
}

/// Appends the strands of \p b to \p a.
void append_curves(CurveSet& a, const CurveSet& b) {
    const auto base = std::uint32_t(a.points.size());
    for (std::uint32_t begin : b.strand_begin) a.strand_begin.push_back(base + begin);
    a.points.insert(a.points.end(), b.points.begin(), b.points.end());
    a.radii.insert(a.radii.end(), b.radii.begin(), b.radii.end());
}

/// The geometry of every shape type but `patch`.
Geometry build_geometry(const SceneObject& s) {
    if (s.type == "obj" || s.type == "ply") return mesh_file_shape(s);
    if (s.type == "rectangle") return rectangle_shape(s);
    if (s.type == "cylinder") return cylinder_shape(s);
    if (s.type == "sphere") return sphere_shape(s);
    if (s.type == "bsplinecurve" || s.type == "linearcurve") return curve_file_shape(s);
    if (s.type == "hair") return hair_file_shape(s);
    unsupported_type(s);
}

// ---------------------------------------------------------------------------------------
// Two-scale fabrics: Loom's bsdf `fabric` on a triangle mesh with UVs

/// The largest `height_scale` of a `fabric` (render::fabric_from_patch's bound).
constexpr double k_max_height_scale = 10;

/// \brief The Error for the `fabric` \p bsdf on \p shape, which is not a triangle mesh
/// (\p mesh false) or is one without UVs.
[[noreturn]] void fabric_needs_uvs(const SceneObject& shape, const SceneObject& bsdf,
                                   bool mesh) {
    fail(shape, fmt::format("{} {}; bsdf 'fabric' ({}) needs a triangle mesh with one UV "
                            "per vertex (obj with vt, ply with u and v, rectangle, "
                            "cylinder)",
                            shape.label(), mesh ? "has no UVs" : "is not a triangle mesh",
                            bsdf.where.str()));
}

/// \brief The patch of the `fabric` \p bsdf: the plies of its loom.patch/1 file as
/// strands in patch space, z scaled by `height_scale` (as render::fabric_from_patch
/// does), and the UV size of one patch. The materials are left to the caller.
render::FabricDesc fabric_patch(const SceneObject& bsdf) {
    render::FabricDesc f;
    f.patch_u = float(positive_float(bsdf, "patch_u"));
    f.patch_v = float(positive_float(bsdf, "patch_v"));
    const double height_scale = bsdf.get_float("height_scale", 1);
    if (!(height_scale > 0 && height_scale <= k_max_height_scale))
        throw Error(fmt::format("height_scale = {} of {} is outside (0, {}]",
                                height_scale, bsdf.label(), k_max_height_scale),
                    where_of(bsdf, "height_scale"));
    const std::filesystem::path path = existing_file(bsdf);
    const PatchFile patch = read_patch_file(path);
    if (!(patch.a.x() > 0 && patch.a.y() == 0 && patch.a.z() == 0 && patch.b.x() == 0
          && patch.b.y() > 0 && patch.b.z() == 0))
        throw Error(
            fmt::format("{} needs a patch with lattice a = (ax, 0, 0) and b = (0, "
                        "by, 0), ax, by > 0; '{}' has a = ({}), b = ({})",
                        bsdf.label(), path.string(), fmt::join(patch.a, ", "),
                        fmt::join(patch.b, ", ")),
            where_of(bsdf, "filename"));
    f.ax = float(patch.a.x());
    f.by = float(patch.b.y());
    for (const PatchPly& ply : patch.plies) {
        CurveSet& set = ply.warp ? f.warp : f.weft;
        set.strand_begin.push_back(std::uint32_t(set.points.size()));
        for (const auto& q : ply.control) {
            set.points.push_back(
                to_point3f(Eigen::Vector3d(q[0], q[1], q[2] * height_scale)));
            set.radii.push_back(float(ply.radius));
        }
    }
    return f;
}

// ---------------------------------------------------------------------------------------
// Integrator, sensor, film, sampler

/// `path`: max_depth (default -1, unbounded) and rr_depth (default 5).
void apply_integrator(const SceneObject& integrator, render::Scene& scene) {
    if (integrator.type != "path") unsupported_type(integrator);
    scene.max_depth = int_in(integrator, "max_depth", -1, -1, 1 << 20);
    scene.rr_depth = int_in(integrator, "rr_depth", 5, 1, 1 << 20);
    integrator.check_all_used();
}

/// rfilter `box` or `gaussian`.
render::PixelFilter pixel_filter(const SceneObject& rfilter) {
    if (rfilter.type != "box" && rfilter.type != "gaussian") unsupported_type(rfilter);
    rfilter.check_all_used();
    return rfilter.type == "box" ? render::PixelFilter::Box
                                 : render::PixelFilter::Gaussian;
}

/// `hdrfilm` (Mitsuba's defaults 768 x 576, gaussian filter when \p film is null).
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

/// `independent` (Mitsuba's defaults 4 samples, seed 0, when \p sampler is null).
void apply_sampler(const SceneObject* sampler, render::Scene& scene) {
    scene.spp = 4;
    scene.seed = 0;
    if (!sampler) return;
    if (sampler->type != "independent") unsupported_type(*sampler);
    scene.spp = int_in(*sampler, "sample_count", 4, 1, k_max_spp);
    scene.seed = std::uint64_t(int_in(*sampler, "seed", 0, 0, INT_MAX));
    sampler->check_all_used();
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

/// \brief Mitsuba's field-of-view rule: `fov` along `fov_axis`, or else `focal_length`
/// (along the diagonal); a diagonal field of view becomes the horizontal one.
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

/// \brief The bsdfs of the warp and weft yarns of \p owner (a `patch` shape or a
/// `fabric` bsdf): its bsdfs named "warp" and "weft", each defaulting to the unnamed one
/// (null if there is none).
std::array<ObjectPtr, 2> patch_bsdfs(const SceneObject& owner) {
    std::array<ObjectPtr, 3> by_role;  // warp, weft, unnamed
    for (const ObjectPtr& bsdf : owner.children_of("bsdf")) {
        const int role = bsdf->name == "warp" ? 0 : bsdf->name == "weft" ? 1 : 2;
        if (role == 2 && !bsdf->name.empty())
            fail(*bsdf,
                 fmt::format("a bsdf inside {} is named 'warp', 'weft' or nothing, "
                             "not '{}'",
                             owner.label(), bsdf->name));
        if (by_role[std::size_t(role)])
            fail(*bsdf,
                 fmt::format("a second bsdf for the same yarns of {}", owner.label()));
        by_role[std::size_t(role)] = bsdf;
    }
    return {by_role[0] ? by_role[0] : by_role[2], by_role[1] ? by_role[1] : by_role[2]};
}

// ---------------------------------------------------------------------------------------
// The builder: scene-wide bookkeeping (materials shared by reference, the default bsdf)

class SceneBuilder {
public:
    render::Scene build(const SceneObject& root);

private:
    void add_sensor(const SceneObject& sensor);
    void add_shape(const SceneObject& shape);
    void add_patch(const SceneObject& shape);
    void add_fabric_shape(const SceneObject& shape, const SceneObject& bsdf);
    int fabric(const SceneObject& bsdf);
    int yarn_material(const SceneObject& fabric, const SceneObject* bsdf,
                      std::string_view role);
    void add_light(const SceneObject& emitter);
    int material(const SceneObject& bsdf);
    int default_material();
    int shape_material(const SceneObject& shape, const SceneObject* bsdf, bool curves);
    RGB area_radiance(const SceneObject& shape, bool mesh);

    render::Scene m_scene;
    std::map<const SceneObject*, int> m_material_of;
    std::map<const SceneObject*, int> m_fabric_of;  ///< index in Scene::fabrics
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
    m_scene.shapes.push_back(render::Shape{std::move(geometry), material, emitted});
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
            m_scene.shapes.push_back(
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
    const int index = fabric(bsdf);
    shape.check_all_used();
    m_scene.shapes.push_back(
        render::Shape{std::move(geometry),
                      m_scene.fabrics[std::size_t(index)].warp_material, RGB(0), index});
}

/// The index of the `fabric` \p bsdf in Scene::fabrics, built once per object (a
/// `<ref>` shares it).
int SceneBuilder::fabric(const SceneObject& bsdf) {
    if (auto it = m_fabric_of.find(&bsdf); it != m_fabric_of.end()) return it->second;
    render::FabricDesc f = fabric_patch(bsdf);
    const std::array<ObjectPtr, 2> yarns = patch_bsdfs(bsdf);
    f.warp_material = yarn_material(bsdf, yarns[0].get(), "warp");
    f.weft_material = yarn_material(bsdf, yarns[1].get(), "weft");
    bsdf.check_all_used();
    m_scene.fabrics.push_back(std::move(f));
    const int index = int(m_scene.fabrics.size()) - 1;
    m_fabric_of[&bsdf] = index;
    return index;
}

/// \brief The fiber material of the \p role ("warp" or "weft") yarns of the `fabric`
/// \p fabric from \p bsdf (null: none given).
int SceneBuilder::yarn_material(const SceneObject& fabric, const SceneObject* bsdf,
                                std::string_view role) {
    if (!bsdf)
        fail(fabric, fmt::format("{} has no bsdf for its {} yarns; nest a fiber bsdf "
                                 "(hair or thread) named '{}', or one unnamed for both",
                                 fabric.label(), role, role));
    const int index = material(*bsdf);
    if (!is_fiber(m_scene.materials[std::size_t(index)]))
        fail(fabric, fmt::format("the {} yarns of {} need a fiber bsdf (hair or thread), "
                                 "not {} ({})",
                                 role, fabric.label(), bsdf->label(), bsdf->where.str()));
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
        fail(shape, fmt::format("{} has no bsdf; curve shapes need a fiber bsdf (hair or "
                                "thread)",
                                shape.label()));
    const int index = bsdf ? material(*bsdf) : default_material();
    if (is_fiber(m_scene.materials[std::size_t(index)]) == curves) return index;
    if (curves)
        fail(shape, fmt::format("{} needs a fiber bsdf (hair or thread), not {} ({})",
                                shape.label(), bsdf->label(), bsdf->where.str()));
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

render::Scene build_scene(const SceneObject& root) {
    return SceneBuilder().build(root);
}

render::Scene load_scene(const std::filesystem::path& path, const SceneDefines& defines) {
    return build_scene(*parse_scene_file(path, defines));
}

}  // namespace loom::io
