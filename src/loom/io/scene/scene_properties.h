#pragma once

// Internal to loom_io: the property readers and transform helpers shared by the scene
// builders (scene_build.cpp, scene_*.cpp). Not part of the module's interface.

#include <Eigen/Core>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/io/scene/scene_xml.h>
#include <loom/math/vec.h>

namespace loom::io::plugins {

using ObjectPtr = std::shared_ptr<const SceneObject>;

// ---------------------------------------------------------------------------------------
// Small helpers

/// Throws Error(what) at \p obj's file:line.
[[noreturn]] void fail(const SceneObject& obj, const std::string& what);

/// "unsupported <category> type '<type>'" at \p obj's file:line.
[[noreturn]] void unsupported_type(const SceneObject& obj);

/// The file:line of \p obj's property \p name, or of \p obj when it has none.
std::string where_of(const SceneObject& obj, std::string_view name);

/// True if \p obj has the property \p name (marking it used: the caller reads it next).
bool has(const SceneObject& obj, std::string_view name);

/// \brief The string property \p name in lower case, which must be one of \p allowed
/// (\p fallback, one of them, when absent).
std::string choice(const SceneObject& obj, std::string_view name, std::string fallback,
                   std::initializer_list<std::string_view> allowed);

/// \brief The one child of \p category of \p obj, or nullptr if none; a second one is
/// an Error at its file:line.
ObjectPtr single_child(const SceneObject& obj, std::string_view category);

/// \brief The integer property \p name, checked to lie in [lo, hi].
int int_in(const SceneObject& obj, std::string_view name, int fallback, int lo, int hi);

/// \brief The float property \p name, checked to be finite and at least \p lo.
double float_at_least(const SceneObject& obj, std::string_view name, double fallback,
                      double lo);

/// \brief The float property \p name, checked to be finite and positive (required when
/// \p fallback is empty).
double positive_float(const SceneObject& obj, std::string_view name,
                      std::optional<double> fallback = {});

/// \brief The resolved `filename` of \p obj, which must name an existing file (so that
/// a missing file is reported at the scene's file:line, not only by the reader).
std::filesystem::path existing_file(const SceneObject& obj);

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
Eigen::Vector3d eigen(const Point3<double>& p);

/// The 3 x 3 linear part of \p m.
Eigen::Matrix3d linear_part(const Matrix4& m);

/// \p m applied to the point \p p.
Eigen::Vector3d transform_point(const Matrix4& m, const Eigen::Vector3d& p);

/// \p p in the renderer's single precision.
Point3<float> to_point3f(const Eigen::Vector3d& p);

/// True if R R^T = I: a rotation, possibly with a reflection.
bool is_orthonormal(const Eigen::Matrix3d& r);

/// The to_world of \p obj (identity when absent).
Matrix4 to_world(const SceneObject& obj);

/// \brief cbrt(|det|) of the linear part of \p m: the scale of a similarity, the mean
/// scale of any other map. A singular \p m is an Error at \p obj.
double uniform_scale(const SceneObject& obj, const Matrix4& m);

}  // namespace loom::io::plugins
