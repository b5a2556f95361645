#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <loom/math/spectrum.h>
#include <loom/math/vec.h>

namespace loom::io {

// The scene IR: what parse_scene_file (scene_xml.h) makes of a Mitsuba 3 scene and the
// build step (scene_build.h) turns into a render scene. Objects and properties keep the
// file and line they were written at, for the build step's messages.

/// \brief Where an object or property was written: the file as it was named (the path
/// given to parse_scene_file, an include's resolved path, or "<string>") and the 1-based
/// line of its tag (0 when unknown).
struct SourceLocation {
    std::string file;
    int line = 0;

    /// "scene.xml:12", or just the file when the line is unknown.
    std::string str() const;
};

/// \brief A 4x4 homogeneous transform acting on column vectors: a local point p maps to
/// M * (p, 1). Mitsuba's `to_world` convention.
using Matrix4 = Eigen::Matrix4d;

/// \brief One typed property tag (`<float name="fov" value="30"/>`).
///
/// The alternatives are, in order, the tags float, integer, boolean, string, rgb (also
/// a grey `spectrum`), point, vector and transform. A string property named `filename`
/// holds the path already resolved against the directory of the file it was written in
/// (see parse_scene_file); every other string is kept as written.
struct Property {
    using Value = std::variant<double, long long, bool, std::string, RGB, Point3<double>,
                               Vec3<double>, Matrix4>;

    std::string name;
    Value value;
    SourceLocation where;
    /// Set by SceneObject's lookups; read by SceneObject::check_all_used.
    mutable bool used = false;
};

/// \brief One object tag (`<bsdf type="hair" id="thread">`) with its properties and the
/// objects nested in it or referenced from it.
///
/// The lookups mark what they return as used, so that after building an object the build
/// step can call check_all_used() and reject anything it does not support. The marks are
/// bookkeeping only (hence mutable) and not thread-safe: build one scene on one thread.
struct SceneObject {
    /// The tag: "scene", "integrator", "sensor", "film", "sampler", "rfilter", "shape",
    /// "bsdf", "emitter" or "texture".
    std::string category;
    /// The plugin name from type= ("perspective", "hair"); "scene" for the root.
    std::string type;
    /// The id= attribute; empty when absent.
    std::string id;
    /// The name= attribute of a nested object or of the `<ref>` that brought it here
    /// (`<texture name="reflectance" ...>`); empty when absent.
    std::string name;
    /// Where the object's tag was written (for a referenced object: where it was
    /// defined).
    SourceLocation where;
    /// Properties in document order, names unique within the object.
    std::vector<Property> properties;
    /// Nested objects and resolved `<ref>`s in document order. A `<ref>` without name=
    /// shares the object it names; one with name= holds a copy carrying that name.
    std::vector<std::shared_ptr<const SceneObject>> children;

    /// "bsdf 'hair'" (just "scene" for the root); for messages.
    std::string label() const;

    /// The property called \p name, marked used; nullptr if there is none.
    const Property* find(std::string_view name) const;

    /// \brief Typed lookups of the property \p name, marked used.
    ///
    /// \param name     The property's name.
    /// \param fallback Returned when the object has no such property. Without one a
    ///                 missing property throws Error("missing property 'name' of
    ///                 <label>", the object's file:line).
    /// \return The value. A property of the wrong type throws Error naming the
    /// property, the object, its type and the expected one, at the property's
    /// file:line. Accepted besides the exact type: an integer for get_float, a float or
    /// integer (grey) for get_rgb, a vector for get_point and a point for get_vector
    /// (Mitsuba stores both alike). get_int also throws for a value outside int's range.
    double get_float(std::string_view name, std::optional<double> fallback = {}) const;
    int get_int(std::string_view name, std::optional<int> fallback = {}) const;
    bool get_bool(std::string_view name, std::optional<bool> fallback = {}) const;
    std::string get_string(std::string_view name,
                           std::optional<std::string> fallback = {}) const;
    RGB get_rgb(std::string_view name, std::optional<RGB> fallback = {}) const;
    Point3<double> get_point(std::string_view name,
                             std::optional<Point3<double>> fallback = {}) const;
    Vec3<double> get_vector(std::string_view name,
                            std::optional<Vec3<double>> fallback = {}) const;
    Matrix4 get_transform(std::string_view name,
                          std::optional<Matrix4> fallback = {}) const;

    /// The first child whose name is \p name, marked used; nullptr if there is none.
    std::shared_ptr<const SceneObject> find_child(std::string_view name) const;

    /// The children of \p category ("shape", "bsdf", ...) in order, marked used.
    std::vector<std::shared_ptr<const SceneObject>> children_of(
        std::string_view category) const;

    /// \brief Throws Error for the first property that no lookup returned ("unsupported
    /// property 'foo' of bsdf 'diffuse'", at the property's file:line), then for the
    /// first child that neither find_child nor children_of returned ("unsupported
    /// emitter 'area' inside shape 'obj'", at the child's file:line).
    ///
    /// A child of the scene that has an id counts as used: it is a declaration for
    /// `<ref>`s (`<bsdf id="thread">` at the top level). Not recursive: the build step
    /// checks each object it builds.
    void check_all_used() const;

private:
    mutable std::set<const SceneObject*> m_used_children;
};

}  // namespace loom::io
