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
#include <loom/math/frame.h>

namespace loom::io::plugins {

namespace {

/// Segments around and along the tessellated `cylinder`.
constexpr int k_cylinder_sides = 256;
constexpr int k_cylinder_rings = 4;
/// Largest patch tile count (tiles_x * tiles_y) accepted.
constexpr int k_max_tiles = 4096;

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
