// The shapes: triangle meshes (obj, ply, rectangle, cylinder), spheres and curves
// (bsplinecurve, linearcurve, hair, and Loom's patch of a loom.patch/1 file).

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <loom/core/error.h>
#include <loom/io/formats/curve_file.h>
#include <loom/io/formats/mesh_file.h>
#include <loom/io/scene/scene_properties.h>
#include <loom/io/scene/scene_shapes.h>
#include <loom/io/schemas/patch_json.h>
#include <loom/render/mesh_primitives.h>

namespace loom::io::plugins {

namespace {

/// Largest patch tile count (tiles_x * tiles_y) accepted.
constexpr int k_max_tiles = 4096;

// ---------------------------------------------------------------------------------------
// Triangle meshes: obj, ply, rectangle, cylinder

/// \brief Maps \p mesh by \p m (render::transform_mesh), which must not be singular.
void transform_mesh(const SceneObject& obj, const Matrix4& m, TriangleMesh& mesh) {
    uniform_scale(obj, m);  // rejects a singular m
    render::transform_mesh(m, mesh);
}

/// \brief Per-vertex normals as the angle-weighted mean of the faces' normals (what
/// Mitsuba computes for a mesh file without normals); +z at a vertex of no face with an
/// area.
std::vector<Normal3<float>> vertex_normals(const TriangleMesh& mesh) {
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
    std::vector<Normal3<float>> normals;
    for (const Eigen::Vector3d& s : sum) {
        const Eigen::Vector3d n =
            s.norm() > 0 ? s.normalized() : Eigen::Vector3d::UnitZ();
        normals.emplace_back(float(n.x()), float(n.y()), float(n.z()));
    }
    return normals;
}

/// \brief Replaces the normals of \p mesh that cannot shade (zero, as `vn 0 0 0` is,
/// or not finite) by vertex_normals': where the file gives no usable shading normal,
/// the faces' own stand in, as in pbrt and Mitsuba.
void replace_degenerate_normals(const SceneObject& s, TriangleMesh& mesh) {
    auto usable = [](const Normal3<float>& n) {
        const float length2 = n.x * n.x + n.y * n.y + n.z * n.z;
        return std::isfinite(length2) && length2 > 0;
    };
    const auto bad = std::ranges::count_if(mesh.normals, std::not_fn(usable));
    if (bad == 0) return;
    spdlog::warn(
        "{}: {} vertex normals are zero or not finite; the faces' normals "
        "replace them",
        s.where.str(), bad);
    const std::vector<Normal3<float>> computed = vertex_normals(mesh);
    for (std::size_t i = 0; i < mesh.normals.size(); ++i)
        if (!usable(mesh.normals[i])) mesh.normals[i] = computed[i];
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
    if (!face_normals && mesh.normals.empty()) mesh.normals = vertex_normals(mesh);
    replace_degenerate_normals(s, mesh);
    if (s.get_bool("flip_normals", false)) flip_mesh(mesh);
    return mesh;
}

/// `rectangle`: the square [-1, 1]^2 at z = 0, normal +z, uv in [0, 1]^2.
TriangleMesh rectangle_shape(const SceneObject& s) {
    TriangleMesh mesh = render::unit_rectangle();
    transform_mesh(s, to_world(s), mesh);
    if (s.get_bool("flip_normals", false)) flip_mesh(mesh);
    return mesh;
}

/// \brief `cylinder`: Mitsuba's open tube from p0 to p1 (local frame: translate(p0) *
/// to_frame(Frame(d)) * scale(r, r, |d|), Duff et al.'s basis), tessellated.
TriangleMesh cylinder_shape(const SceneObject& s) {
    const Eigen::Vector3d p0 = eigen(s.get_point("p0", Point3<double>(0, 0, 0)));
    const Eigen::Vector3d p1 = eigen(s.get_point("p1", Point3<double>(0, 0, 1)));
    const double radius = positive_float(s, "radius", 1);
    if (!((p1 - p0).norm() > 0)) fail(s, "p0 and p1 of shape 'cylinder' coincide");
    const Matrix4 local = render::cylinder_frame(p0, p1, radius);
    TriangleMesh mesh = render::unit_tube();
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

}  // namespace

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

void append_curves(CurveSet& a, const CurveSet& b) {
    const auto base = std::uint32_t(a.points.size());
    for (std::uint32_t begin : b.strand_begin) a.strand_begin.push_back(base + begin);
    a.points.insert(a.points.end(), b.points.begin(), b.points.end());
    a.radii.insert(a.radii.end(), b.radii.begin(), b.radii.end());
}

Geometry build_geometry(const SceneObject& s) {
    if (s.type == "obj" || s.type == "ply") return mesh_file_shape(s);
    if (s.type == "rectangle") return rectangle_shape(s);
    if (s.type == "cylinder") return cylinder_shape(s);
    if (s.type == "sphere") return sphere_shape(s);
    if (s.type == "bsplinecurve" || s.type == "linearcurve") return curve_file_shape(s);
    if (s.type == "hair") return hair_file_shape(s);
    unsupported_type(s);
}

}  // namespace loom::io::plugins
