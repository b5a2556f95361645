#include <Eigen/Dense>
#include <cmath>
#include <cstdint>

#include <loom/math/frame.h>
#include <loom/math/scalar.h>
#include <loom/render/mesh_primitives.h>

namespace loom::render {

TriangleMesh unit_rectangle() {
    TriangleMesh mesh;
    mesh.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
    mesh.normals.assign(4, Normal3<float>(0, 0, 1));
    mesh.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
    return mesh;
}

TriangleMesh unit_tube() {
    TriangleMesh mesh;
    const int columns = k_tube_sides + 1;
    for (int k = 0; k <= k_tube_rings; ++k)
        for (int i = 0; i < columns; ++i) {
            const double phi = 2 * Pi * double(i % k_tube_sides) / k_tube_sides;
            const float c = float(std::cos(phi)), s = float(std::sin(phi));
            const float z = float(k) / float(k_tube_rings);
            mesh.positions.emplace_back(c, s, z);
            mesh.normals.emplace_back(c, s, 0.0f);
            mesh.uvs.push_back({float(i) / float(k_tube_sides), z});
        }
    auto index = [&](int i, int k) { return std::uint32_t(k * columns + i); };
    for (int k = 0; k < k_tube_rings; ++k)
        for (int i = 0; i < k_tube_sides; ++i) {
            const std::uint32_t a = index(i, k), b = index(i + 1, k), c = index(i, k + 1),
                                d = index(i + 1, k + 1);
            mesh.triangles.push_back({a, b, c});
            mesh.triangles.push_back({b, d, c});
        }
    return mesh;
}

Eigen::Matrix4d cylinder_frame(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                               double radius) {
    const Eigen::Vector3d d = p1 - p0;
    const Eigen::Vector3d axis = d.normalized();
    const Frame<double> f = Frame<double>::from_z({axis.x(), axis.y(), axis.z()});
    Eigen::Matrix4d local = Eigen::Matrix4d::Identity();
    local.block<3, 1>(0, 0) = radius * Eigen::Vector3d(f.x.x, f.x.y, f.x.z);
    local.block<3, 1>(0, 1) = radius * Eigen::Vector3d(f.y.x, f.y.y, f.y.z);
    local.block<3, 1>(0, 2) = d;
    local.block<3, 1>(0, 3) = p0;
    return local;
}

void transform_mesh(const Eigen::Matrix4d& m, TriangleMesh& mesh) {
    const Eigen::Matrix3d linear = m.topLeftCorner<3, 3>();
    const Eigen::Matrix3d normal_matrix = linear.inverse().transpose();
    for (Point3<float>& p : mesh.positions) {
        const Eigen::Vector3d q =
            linear * Eigen::Vector3d(p.x, p.y, p.z) + m.topRightCorner<3, 1>();
        p = {float(q.x()), float(q.y()), float(q.z())};
    }
    for (Normal3<float>& n : mesh.normals) {
        const Eigen::Vector3d t =
            (normal_matrix * Eigen::Vector3d(n.x, n.y, n.z)).normalized();
        n = {float(t.x()), float(t.y()), float(t.z())};
    }
}

}  // namespace loom::render
