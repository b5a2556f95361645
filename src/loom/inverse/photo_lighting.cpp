#include <algorithm>
#include <cmath>

#include <loom/core/error.h>
#include <loom/inverse/photo_lighting.h>
#include <loom/math/scalar.h>

namespace loom::inverse {

namespace {

/// The component of \p v across the axis, unit; zero if \p v lies along it.
Eigen::Vector3d across(const ThreadAxis& axis, const Eigen::Vector3d& v) {
    const Eigen::Vector3d w = v - v.dot(axis.direction) * axis.direction;
    const double n = w.norm();
    return n > 1e-9 * std::max(1.0, v.norm()) ? Eigen::Vector3d(w / n)
                                              : Eigen::Vector3d::Zero();
}

Eigen::Vector3d to_eigen(const Point3<float>& p) {
    return {double(p.x), double(p.y), double(p.z)};
}

}  // namespace

ThreadAxis thread_axis(const render::CurveSet& thread) {
    require(!thread.points.empty(), "the thread has no control points", "capture");
    ThreadAxis axis;
    for (const Point3<float>& p : thread.points) axis.center += to_eigen(p);
    axis.center /= double(thread.points.size());
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    for (const Point3<float>& p : thread.points) {
        const Eigen::Vector3d d = to_eigen(p) - axis.center;
        scatter += d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scatter);
    axis.direction = eigen.eigenvectors().col(2).normalized();
    return axis;
}

double light_azimuth_from_camera(const ThreadAxis& axis, const Photo& photo) {
    const Eigen::Vector3d camera =
        across(axis, photo.camera.to_world.block<3, 1>(0, 3) - axis.center);
    double largest = -1;
    const auto consider = [&](const Eigen::Vector3d& towards_light) {
        const Eigen::Vector3d light = across(axis, towards_light);
        if (light.isZero() || camera.isZero()) return;
        largest = std::max(
            largest, std::acos(std::clamp(camera.dot(light), -1.0, 1.0)) * 180 / Pi);
    };
    for (const render::Light& l : photo.lights) {
        if (const auto* p = std::get_if<render::PointLight>(&l))
            consider(to_eigen(p->position) - axis.center);
        else if (const auto* d = std::get_if<render::DirectionalLight>(&l))
            consider(-Eigen::Vector3d(d->direction.x, d->direction.y, d->direction.z));
    }
    for (const render::Shape& s : photo.emitters)
        if (const auto* mesh = std::get_if<render::TriangleMesh>(&s.geometry);
            mesh && !mesh->positions.empty()) {
            Eigen::Vector3d c = Eigen::Vector3d::Zero();
            for (const Point3<float>& p : mesh->positions) c += to_eigen(p);
            consider(c / double(mesh->positions.size()) - axis.center);
        }
    return largest;
}

bool is_backlit(const ThreadAxis& axis, const Photo& photo) {
    return light_azimuth_from_camera(axis, photo) > k_backlit_azimuth_deg;
}

}  // namespace loom::inverse
