#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <string_view>

#include <loom/io/scene/scene_object.h>

namespace loom::io {

// The parsing half of the scene loader: Mitsuba 3 scene XML (the subset docs/scenes.md
// lists) to the scene IR (scene_object.h) that the build step turns into a render scene,
// and the IR back to XML. Nothing here knows which plugin types exist; it checks the
// tags, attributes and values, and keeps the file and line of every object and property
// for the build step's messages.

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
