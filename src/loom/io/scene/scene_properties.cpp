// The small helpers of the scene builders: property readers with their checks, and the
// transforms of points and frames (to_world).

#include <Eigen/LU>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <loom/core/error.h>
#include <loom/io/formats/text_scan.h>
#include <loom/io/scene/scene_properties.h>

namespace loom::io::plugins {

using detail::lower;

[[noreturn]] void fail(const SceneObject& obj, const std::string& what) {
    throw Error(what, obj.where.str());
}

[[noreturn]] void unsupported_type(const SceneObject& obj) {
    fail(obj, fmt::format("unsupported {} type '{}'", obj.category, obj.type));
}

std::string where_of(const SceneObject& obj, std::string_view name) {
    const Property* p = obj.find(name);
    return p ? p->where.str() : obj.where.str();
}

bool has(const SceneObject& obj, std::string_view name) {
    return obj.find(name) != nullptr;
}

std::string choice(const SceneObject& obj, std::string_view name, std::string fallback,
                   std::initializer_list<std::string_view> allowed) {
    const std::string value = lower(obj.get_string(name, std::move(fallback)));
    for (std::string_view a : allowed)
        if (value == a) return value;
    throw Error(fmt::format("{} '{}' of {} is not supported; expected one of {}", name,
                            value, obj.label(), fmt::join(allowed, ", ")),
                where_of(obj, name));
}

ObjectPtr single_child(const SceneObject& obj, std::string_view category) {
    const std::vector<ObjectPtr> children = obj.children_of(category);
    if (children.size() > 1)
        fail(*children[1], fmt::format("more than one {} inside {}; Loom takes one",
                                       category, obj.label()));
    return children.empty() ? nullptr : children.front();
}

int int_in(const SceneObject& obj, std::string_view name, int fallback, int lo, int hi) {
    const int value = obj.get_int(name, fallback);
    if (value < lo || value > hi)
        throw Error(fmt::format("{} = {} of {} is outside [{}, {}]", name, value,
                                obj.label(), lo, hi),
                    where_of(obj, name));
    return value;
}

double float_at_least(const SceneObject& obj, std::string_view name, double fallback,
                      double lo) {
    const double value = obj.get_float(name, fallback);
    if (!(std::isfinite(value) && value >= lo))
        throw Error(fmt::format("{} = {} of {} must be finite and >= {}", name, value,
                                obj.label(), lo),
                    where_of(obj, name));
    return value;
}

double positive_float(const SceneObject& obj, std::string_view name,
                      std::optional<double> fallback) {
    const double value = obj.get_float(name, fallback);
    if (!(std::isfinite(value) && value > 0))
        throw Error(
            fmt::format("{} = {} of {} must be finite and > 0", name, value, obj.label()),
            where_of(obj, name));
    return value;
}

std::filesystem::path existing_file(const SceneObject& obj) {
    const std::filesystem::path path = obj.get_string("filename");
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        throw Error(fmt::format("cannot find the file '{}' (filename of {})",
                                path.string(), obj.label()),
                    where_of(obj, "filename"));
    return path;
}

Eigen::Vector3d eigen(const Point3<double>& p) {
    return {p.x, p.y, p.z};
}

Eigen::Matrix3d linear_part(const Matrix4& m) {
    return m.topLeftCorner<3, 3>();
}

Eigen::Vector3d transform_point(const Matrix4& m, const Eigen::Vector3d& p) {
    return linear_part(m) * p + m.topRightCorner<3, 1>();
}

Point3<float> to_point3f(const Eigen::Vector3d& p) {
    return {float(p.x()), float(p.y()), float(p.z())};
}

bool is_orthonormal(const Eigen::Matrix3d& r) {
    return (r * r.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-4;
}

Matrix4 to_world(const SceneObject& obj) {
    return obj.get_transform("to_world", Matrix4::Identity());
}

double uniform_scale(const SceneObject& obj, const Matrix4& m) {
    const double det = linear_part(m).determinant();
    if (!(std::abs(det) > 0 && std::isfinite(det)))
        throw Error(fmt::format("to_world of {} is singular", obj.label()),
                    where_of(obj, "to_world"));
    return std::cbrt(std::abs(det));
}

}  // namespace loom::io::plugins
