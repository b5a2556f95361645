#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <map>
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

// The parsing half of the scene loader: Mitsuba 3 scene XML (the subset docs/scenes.md
// lists) to an intermediate representation that the build
// step turns into a render scene. Nothing here knows which plugin types exist; it checks
// the tags, attributes and values, and keeps the file and line of every object and
// property for the build step's messages.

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

/// Values for `$name` in attribute values (`loom render -D spp=16`); they override the
/// scene's `<default>`s.
using SceneDefines = std::map<std::string, std::string>;

/// \brief Parses a Mitsuba 3 scene file into its root object (category "scene").
///
/// Supported, with Mitsuba 3's rules:
/// - root `<scene version="M.m.p">`, version 2.x or 3.x (older scenes use camelCase
///   names, which Loom does not upgrade);
/// - object tags integrator, sensor, film, sampler, rfilter, shape, bsdf, emitter,
///   texture with type=, optional id= and name=;
/// - property tags float, integer, boolean (true/false, any case), string, rgb ("r, g,
///   b" or one grey value), spectrum (one grey value only; wavelength:value lists and
///   files are an Error "spectral values are not supported; use rgb"), point and vector
///   (value="x, y, z", value="v" for all three, or x=/y=/z= defaulting to 0) and
///   transform; lists are separated by commas and/or white space;
/// - in `<transform>`, composed in document order, each new one applied after the ones
///   before (left-multiplied): translate (value= or x/y/z, default 0), scale (value= one
///   or three numbers, or x/y/z, default 1), rotate (axis as value= or x/y/z, angle= in
///   degrees, right-handed), matrix (value= 16 numbers row-major, or 9 for the 3x3
///   part), lookat (see below);
/// - `<default name value>`, overridden by \p defines; `$name` in any attribute value is
///   replaced by the longest define or default name following the `$`, and a `$`
///   that matches none is an Error. Defaults apply from where they are written on. A
///   define that names no `<default>` and replaces no `$name` anywhere in the scene (a
///   misspelt `-D`) is an Error ("-D nosuch is not used by the scene", the scene file);
/// - `<include filename>`, relative to the including file: a `<scene>` root merges its
///   contents into the including object, any other root is parsed in place of the
///   include. Nesting deeper than 16 (an include cycle) is an Error;
/// - id= unique in the whole scene, `<ref id [name]>` to an object defined earlier in
///   the document (Mitsuba also allows later ones; Loom does not).
///
/// Objects nest at most 100 levels deep, counting the levels a `<ref>` brings in with
/// its object ("nesting deeper than 100 levels" at the tag that would go deeper), so that
/// the returned tree can be walked recursively. Every number (of a float, rgb, point,
/// vector or transform) is at most 1e15 in magnitude, the bound on coordinates,
/// scales and matrix entries of every reader in io.
///
/// `<lookat origin target [up]>` is Mitsuba's Transform4f::look_at: with d =
/// normalize(target - origin), left = normalize(cross(up, d)) and u = cross(d, left),
/// the matrix columns are [left, u, d, origin], so the camera looks along local +z with
/// local +y up and local +x to the image's left. A missing or zero up is chosen
/// perpendicular to d (Duff et al. 2017, as Mitsuba does); a zero d or an up parallel
/// to d is an Error.
///
/// A relative string property `filename` is resolved against the directory of the file
/// that contains it; in an included file in another directory, when that path does not
/// exist but the one relative to the main scene's directory does, the latter (Mitsuba
/// resolves every path against the main scene's directory).
///
/// \param path    The scene file.
/// \param defines Values for `$name`, overriding `<default>`s.
/// \return The root object; its children are the top-level objects in document order.
/// Throws Error("what", "file:line") for malformed XML, an unknown tag ("unknown tag
/// <foo>"), a tag where it may not be (a property outside an object, a transform
/// operation outside `<transform>`, anything inside a property), a missing or unexpected
/// attribute, a value that is not a number ("'abc' is not a number") or not the count
/// of numbers its tag needs, a number beyond 1e15 in magnitude, a duplicate id or
/// property name, an unknown ref, nesting deeper than 100 levels, a define the scene
/// does not use, an unreadable file, and a root that is not `<scene>`.
std::shared_ptr<const SceneObject> parse_scene_file(const std::filesystem::path& path,
                                                    const SceneDefines& defines = {});

/// \brief parse_scene_file on \p text, named "<string>" in locations, with includes and
/// filenames resolved against \p base_dir.
std::shared_ptr<const SceneObject> parse_scene_string(
    std::string_view text, const std::filesystem::path& base_dir,
    const SceneDefines& defines = {});

/// \brief The Mitsuba 3 XML of a parsed scene: what Loom read, with every `<default>`,
/// `$name` and `<include>` already resolved, so the text has none of them.
///
/// The root is written as `<scene version="3.0.0">`, each object as its category's tag
/// with its type=, id= and name= (those not empty), properties before nested objects,
/// each in its own order. Properties are typed tags: float, integer, boolean, string,
/// rgb and point or vector (value="x, y, z"), and a transform as one `<matrix>` of its 16
/// numbers row-major. Numbers are written in the shortest form that reads back to the
/// same bits; attribute values are XML-escaped (tabs and line breaks as character
/// references); filenames, already absolute after parsing, are written as they are. An
/// object that appears more than once (the same shared_ptr: one bsdf used by two shapes)
/// is written at its first place and then as `<ref id="..."/>` (`<ref name="..."
/// id="..."/>` for a named child), and one without an id gets a new one ("bsdf_1"); a
/// named copy of an object with the same id, which a `<ref name= id=>` makes, is written
/// as such a ref too.
///
/// For every \p root that parse_scene_file or parse_scene_string returns,
/// parse_scene_string(write_scene_xml(root)) gives the same tree: the same categories,
/// types, ids, names, properties with bit-identical values and children in the same
/// order, sharing the same objects (only the source locations differ).
///
/// Throws Error for what Mitsuba XML cannot express: a `$` in a value (it would be read
/// as a parameter) and two different objects with the same id, at the object's or the
/// property's file:line.
std::string write_scene_xml(const SceneObject& root);

}  // namespace loom::io
