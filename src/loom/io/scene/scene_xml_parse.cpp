// parse_scene_file and parse_scene_string: Mitsuba 3 XML, with its defaults, `$name`s and
// includes resolved, to the scene IR (scene_object.h).

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <numbers>

#include <fmt/format.h>
#include <pugixml.hpp>

#include <loom/core/error.h>
#include <loom/io/formats/text_scan.h>
#include <loom/io/scene/scene_xml.h>
#include <loom/render/camera.h>

namespace loom::io {

namespace {

constexpr int k_max_include_depth = 16;
/// Objects nest at most this deep, counting those a `<ref>` brings in (parse_scene_file).
constexpr int k_max_object_depth = 100;

constexpr std::array<std::string_view, 9> k_categories = {
    "integrator", "sensor", "film",    "sampler", "rfilter",
    "shape",      "bsdf",   "emitter", "texture"};
constexpr std::array<std::string_view, 9> k_property_tags = {
    "float",    "integer", "boolean", "string",   "rgb",
    "spectrum", "point",   "vector",  "transform"};
constexpr std::array<std::string_view, 5> k_transform_ops = {"translate", "rotate",
                                                             "scale", "matrix", "lookat"};

template <std::size_t N>
bool is_one_of(std::string_view tag, const std::array<std::string_view, N>& tags) {
    return std::find(tags.begin(), tags.end(), tag) != tags.end();
}

std::string_view trim(std::string_view s) {
    auto is_space = [](char c) { return std::isspace((unsigned char)c); };
    auto first = std::find_if_not(s.begin(), s.end(), is_space);
    auto last = std::find_if_not(s.rbegin(), s.rend(), is_space).base();
    return first < last
               ? s.substr(std::size_t(first - s.begin()), std::size_t(last - first))
               : std::string_view();
}

/// Pieces of \p text between commas and white space (Mitsuba's list syntax).
std::vector<std::string_view> tokenize(std::string_view text) {
    std::vector<std::string_view> tokens;
    auto is_separator = [](char c) { return c == ',' || std::isspace((unsigned char)c); };
    for (auto it = text.begin(); it != text.end();) {
        it = std::find_if_not(it, text.end(), is_separator);
        auto end = std::find_if(it, text.end(), is_separator);
        if (it != end) tokens.emplace_back(&*it, std::size_t(end - it));
        it = end;
    }
    return tokens;
}

/// The contents of the regular file \p path; throws Error(\p what, \p where) when it
/// is missing, not a regular file or cannot be read.
std::string read_text(const std::filesystem::path& path, const std::string& what,
                      const std::string& where) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) throw Error(what, where);
    try {
        return detail::read_file(path);
    } catch (const Error&) {
        throw Error(what, where);
    }
}

/// One parsed XML text (scene file, include or string); its nodes live as long as it.
class SourceFile {
public:
    /// Parses \p text; throws Error("malformed XML: ...", name:line).
    SourceFile(std::string name, std::filesystem::path dir, std::string text, int depth)
        : m_name(std::move(name)),
          m_dir(std::move(dir)),
          m_text(std::move(text)),
          m_depth(depth) {
        for (std::size_t i = 0; i < m_text.size(); ++i)
            if (m_text[i] == '\n') m_newlines.push_back(i);
        pugi::xml_parse_result result = m_doc.load_buffer(
            m_text.data(), m_text.size(), pugi::parse_default, pugi::encoding_utf8);
        if (!result)
            throw Error(fmt::format("malformed XML: {}", result.description()),
                        location(result.offset).str());
    }
    SourceFile(const SourceFile&) = delete;
    SourceFile& operator=(const SourceFile&) = delete;

    /// The directory relative paths in this file are resolved against.
    const std::filesystem::path& dir() const { return m_dir; }
    /// 0 for the scene itself, n for a file included n levels down.
    int depth() const { return m_depth; }

    /// The single root element; throws Error if there is none or more than one.
    pugi::xml_node root() const {
        pugi::xml_node root = m_doc.document_element();
        if (!root) throw Error("no root element", m_name);
        for (pugi::xml_node n = root.next_sibling(); n; n = n.next_sibling())
            if (n.type() == pugi::node_element)
                throw Error(fmt::format("a second root element <{}>", n.name()),
                            at(n).str());
        return root;
    }

    SourceLocation at(const pugi::xml_node& node) const {
        return location(node.offset_debug());
    }

private:
    SourceLocation location(std::ptrdiff_t offset) const {
        if (offset < 0) return {m_name, 0};
        auto before =
            std::lower_bound(m_newlines.begin(), m_newlines.end(), std::size_t(offset));
        return {m_name, int(before - m_newlines.begin()) + 1};
    }

    std::string m_name;
    std::filesystem::path m_dir;
    std::string m_text;
    int m_depth;
    std::vector<std::size_t> m_newlines;  ///< byte offsets of the '\n's
    pugi::xml_document m_doc;
};

/// `$name` values: the defines, then the defaults met so far.
struct Params {
    std::map<std::string, std::string> values;
    /// The names substituted so far (to find defines the scene does not use).
    mutable std::set<std::string> used;
};

/// One XML element of a SourceFile, with `$name` substitution and checks of its
/// attributes.
class Element {
public:
    Element(const SourceFile& file, pugi::xml_node node, const Params& params)
        : m_file(file), m_node(node), m_params(params) {}

    const SourceFile& file() const { return m_file; }
    const pugi::xml_node& node() const { return m_node; }
    std::string_view tag() const { return m_node.name(); }
    SourceLocation where() const { return m_file.at(m_node); }

    [[noreturn]] void fail(const std::string& what) const {
        throw Error(what, where().str());
    }

    /// Throws unless the node is an element (not text), naming at most 40 characters of
    /// the text's first line, at that line.
    void require_element() const {
        if (m_node.type() == pugi::node_element) return;
        const std::string_view value = m_node.value();
        const std::string_view text = trim(value);
        SourceLocation at = where();
        const std::size_t start =
            text.empty() ? 0 : std::size_t(text.data() - value.data());
        at.line += int(std::count(value.begin(), value.begin() + start, '\n'));
        const std::string_view line = trim(text.substr(0, text.find_first_of("\r\n")));
        const std::string shown(line.substr(0, 40));
        throw Error(fmt::format("unexpected text '{}{}'", shown,
                                shown.size() < text.size() ? "..." : ""),
                    at.str());
    }

    /// Throws unless the element has no children and no text.
    void require_empty() const {
        if (m_node.first_child()) fail(fmt::format("<{}> cannot have contents", tag()));
    }

    /// Throws for the first attribute not in \p allowed.
    void allow(std::initializer_list<std::string_view> allowed) const {
        for (pugi::xml_attribute a : m_node.attributes())
            if (std::find(allowed.begin(), allowed.end(), a.name()) == allowed.end())
                fail(fmt::format("unexpected attribute '{}' in <{}>", a.name(), tag()));
    }

    bool has(const char* attribute) const { return bool(m_node.attribute(attribute)); }

    /// The attribute's value after `$name` substitution; nullopt when absent.
    std::optional<std::string> get(const char* attribute) const {
        pugi::xml_attribute a = m_node.attribute(attribute);
        if (!a) return std::nullopt;
        return substitute(a.value());
    }

    std::string require(const char* attribute) const {
        if (std::optional<std::string> value = get(attribute)) return *value;
        fail(fmt::format("missing attribute '{}' in <{}>", attribute, tag()));
    }

private:
    /// Replaces each `$` and the longest parameter name after it by the value.
    std::string substitute(std::string_view text) const {
        std::string out;
        for (std::size_t i = 0; i < text.size();) {
            if (text[i] != '$') {
                out += text[i++];
                continue;
            }
            std::string_view rest = text.substr(i + 1);
            const decltype(m_params.values)::value_type* best = nullptr;
            for (const auto& param : m_params.values)
                if (rest.starts_with(param.first)
                    && (!best || param.first.size() > best->first.size()))
                    best = &param;
            if (!best) fail(fmt::format("undefined parameter '${}'", identifier(rest)));
            m_params.used.insert(best->first);
            out += best->second;
            i += 1 + best->first.size();
        }
        return out;
    }

    static std::string_view identifier(std::string_view text) {
        auto end = std::find_if(text.begin(), text.end(), [](char c) {
            return !std::isalnum((unsigned char)c) && c != '_';
        });
        return text.substr(0, std::size_t(end - text.begin()));
    }

    const SourceFile& m_file;
    pugi::xml_node m_node;
    const Params& m_params;
};

// ---- Values

/// \p text as a T by std::from_chars, all of it; throws naming \p kind otherwise.
template <typename T>
T parse_whole(const Element& e, std::string_view text, const char* kind) {
    std::string_view t = trim(text);
    if (t.size() > 1 && t[0] == '+' && t[1] != '-')
        t.remove_prefix(1);  // from_chars: no '+'
    T value{};
    auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
    if (ec == std::errc::result_out_of_range)
        e.fail(fmt::format("'{}' is out of range", text));
    if (t.empty() || ec != std::errc() || end != t.data() + t.size())
        e.fail(fmt::format("'{}' is not {}", text, kind));
    return value;
}

double parse_number(const Element& e, std::string_view text) {
    double value = parse_whole<double>(e, text, "a number");
    if (!std::isfinite(value)) e.fail(fmt::format("'{}' is not a finite number", text));
    return detail::bounded(value, fmt::format("'{}'", text), e.where().str());
}

long long parse_integer(const Element& e, std::string_view text) {
    return parse_whole<long long>(e, text, "an integer");
}

bool parse_boolean(const Element& e, std::string_view text) {
    std::string lower(trim(text));
    for (char& c : lower) c = char(std::tolower((unsigned char)c));
    if (lower != "true" && lower != "false")
        e.fail(fmt::format("'{}' is not a boolean (true or false)", text));
    return lower == "true";
}

std::vector<double> parse_numbers(const Element& e, std::string_view text) {
    std::vector<double> values;
    for (std::string_view token : tokenize(text))
        values.push_back(parse_number(e, token));
    return values;
}

/// One value for all three components or three values.
Eigen::Vector3d parse_one_or_three(const Element& e, std::string_view text) {
    std::vector<double> v = parse_numbers(e, text);
    if (v.size() == 1) return Eigen::Vector3d::Constant(v[0]);
    if (v.size() != 3)
        e.fail(fmt::format("<{}> needs 1 or 3 numbers, got {}", e.tag(), v.size()));
    return {v[0], v[1], v[2]};
}

/// The three numbers of the attribute \p attribute.
Eigen::Vector3d parse_triple(const Element& e, const char* attribute) {
    std::vector<double> v = parse_numbers(e, e.require(attribute));
    if (v.size() != 3)
        e.fail(fmt::format("{}= of <{}> needs 3 numbers, got {}", attribute, e.tag(),
                           v.size()));
    return {v[0], v[1], v[2]};
}

/// value="x, y, z" (or one value for all), else x=, y=, z= with \p fallback for those
/// absent.
Eigen::Vector3d parse_xyz(const Element& e, double fallback) {
    if (std::optional<std::string> value = e.get("value")) {
        if (e.has("x") || e.has("y") || e.has("z"))
            e.fail(fmt::format("<{}> takes value= or x=, y=, z=, not both", e.tag()));
        return parse_one_or_three(e, *value);
    }
    Eigen::Vector3d v;
    const char* axes[] = {"x", "y", "z"};
    for (int i = 0; i < 3; ++i) {
        std::optional<std::string> a = e.get(axes[i]);
        v[i] = a ? parse_number(e, *a) : fallback;
    }
    return v;
}

RGB parse_rgb(const Element& e, std::string_view text) {
    Eigen::Vector3d c = parse_one_or_three(e, text);
    return RGB(Float(c[0]), Float(c[1]), Float(c[2]));
}

/// A grey `spectrum`: one number; anything spectral is an Error.
RGB parse_spectrum(const Element& e) {
    const char* unsupported = "spectral values are not supported; use rgb";
    if (e.has("filename")) e.fail(unsupported);
    std::string value = e.require("value");
    std::vector<std::string_view> tokens = tokenize(value);
    if (tokens.size() != 1 || tokens[0].find(':') != std::string_view::npos)
        e.fail(unsupported);
    return RGB(Float(parse_number(e, tokens[0])));
}

// ---- Transforms

Matrix4 translation(const Eigen::Vector3d& t) {
    Matrix4 m = Matrix4::Identity();
    m.block<3, 1>(0, 3) = t;
    return m;
}

Matrix4 linear(const Eigen::Matrix3d& a) {
    Matrix4 m = Matrix4::Identity();
    m.block<3, 3>(0, 0) = a;
    return m;
}

Matrix4 rotation(const Element& e) {
    e.allow({"value", "x", "y", "z", "angle"});
    Eigen::Vector3d axis = parse_xyz(e, 0);
    double degrees = parse_number(e, e.require("angle"));
    if (axis.squaredNorm() == 0) e.fail("<rotate> needs a non-zero axis");
    double radians = degrees * std::numbers::pi / 180;
    return linear(Eigen::AngleAxisd(radians, axis.normalized()).toRotationMatrix());
}

/// value= 16 numbers row-major, or 9 for the 3x3 part.
Matrix4 matrix(const Element& e) {
    e.allow({"value"});
    std::vector<double> v = parse_numbers(e, e.require("value"));
    if (v.size() != 16 && v.size() != 9)
        e.fail(fmt::format("<matrix> needs 16 numbers (or 9), got {}", v.size()));
    int n = v.size() == 16 ? 4 : 3;
    Matrix4 m = Matrix4::Identity();
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) m(i, j) = v[std::size_t(i * n + j)];
    return m;
}

/// `<lookat origin target [up]>`: render::look_at, its errors at the tag.
Matrix4 lookat_operation(const Element& e) {
    e.allow({"origin", "target", "up"});
    const Eigen::Vector3d origin = parse_triple(e, "origin");
    const Eigen::Vector3d target = parse_triple(e, "target");
    const Eigen::Vector3d up =
        e.has("up") ? parse_triple(e, "up") : Eigen::Vector3d::Zero();
    try {
        return render::look_at(origin, target, up);
    } catch (const Error& err) {
        e.fail("<lookat> " + err.message());
    }
}

/// One operation inside `<transform>`.
Matrix4 transform_operation(const Element& e) {
    e.require_element();
    std::string_view tag = e.tag();
    if (!is_one_of(tag, k_transform_ops))
        e.fail(
            fmt::format("<transform> may only contain translate, rotate, scale, "
                        "matrix and lookat, not <{}>",
                        tag));
    e.require_empty();
    if (tag == "rotate") return rotation(e);
    if (tag == "matrix") return matrix(e);
    if (tag == "lookat") return lookat_operation(e);
    e.allow({"value", "x", "y", "z"});
    if (tag == "translate") return translation(parse_xyz(e, 0));
    return linear(parse_xyz(e, 1).asDiagonal());
}

// ---- The document

void check_version(const Element& e) {
    std::string version = e.require("version");
    std::vector<std::string_view> parts;
    for (std::string_view rest = version;;) {
        std::size_t dot = rest.find('.');
        parts.push_back(rest.substr(0, dot));
        if (dot == std::string_view::npos) break;
        rest.remove_prefix(dot + 1);
    }
    auto is_number = [](std::string_view p) {
        return !p.empty() && std::all_of(p.begin(), p.end(), [](char c) {
            return std::isdigit((unsigned char)c);
        });
    };
    if (parts.size() != 3 || !std::all_of(parts.begin(), parts.end(), is_number))
        e.fail(fmt::format("'{}' is not a version (major.minor.patch)", version));
    if (parts[0] != "2" && parts[0] != "3")
        e.fail(
            fmt::format("scene version {} is not supported (Loom reads Mitsuba 2 and 3 "
                        "scenes)",
                        version));
}

/// Reads the elements of one scene and its includes into SceneObjects.
class Parser {
public:
    Parser(const SceneDefines& defines, std::filesystem::path main_dir)
        : m_params{{defines.begin(), defines.end()}, {}},
          m_defines(defines),
          m_main_dir(std::move(main_dir)) {
        for (const auto& define : defines)
            require(!define.first.empty(), "a define needs a name");
    }

    std::shared_ptr<const SceneObject> parse_root(const SourceFile& file) {
        Element e(file, file.root(), m_params);
        if (e.tag() != "scene")
            e.fail(fmt::format("the root element must be <scene>, not <{}>", e.tag()));
        e.allow({"version"});
        check_version(e);
        auto scene = std::make_shared<SceneObject>();
        scene->category = scene->type = "scene";
        scene->where = e.where();
        parse_children(file, e.node(), *scene);
        for (const auto& define : m_defines)
            if (!m_params.used.contains(define.first)
                && !m_declared.contains(define.first))
                throw Error(fmt::format("-D {} is not used by the scene", define.first),
                            scene->where.file);
        return scene;
    }

private:
    void parse_children(const SourceFile& file, const pugi::xml_node& node,
                        SceneObject& parent) {
        for (pugi::xml_node child : node.children()) parse_node(file, child, parent);
    }

    void parse_node(const SourceFile& file, const pugi::xml_node& node,
                    SceneObject& parent) {
        Element e(file, node, m_params);
        e.require_element();
        std::string_view tag = e.tag();
        if (is_one_of(tag, k_categories)) return parse_object(e, parent);
        if (is_one_of(tag, k_property_tags)) return parse_property(e, parent);
        if (tag == "ref") return parse_ref(e, parent);
        if (tag == "default") return parse_default(e);
        if (tag == "include") return parse_include(e, parent);
        if (is_one_of(tag, k_transform_ops))
            e.fail(fmt::format("<{}> may only appear inside <transform>", tag));
        if (tag == "scene") e.fail("<scene> may only be the root element");
        e.fail(fmt::format("unknown tag <{}>", tag));
    }

    void parse_object(const Element& e, SceneObject& parent) {
        e.allow({"type", "id", "name"});
        check_depth(e, 1);
        auto object = std::make_shared<SceneObject>();
        object->category = e.tag();
        object->type = e.require("type");
        object->id = e.get("id").value_or("");
        object->name = e.get("name").value_or("");
        object->where = e.where();
        ++m_depth;
        parse_children(e.file(), e.node(), *object);
        --m_depth;
        int height = 0;
        for (const auto& child : object->children)
            height = std::max(height, m_height.at(child.get()));
        m_height[object.get()] = height + 1;
        if (!object->id.empty()) add_id(e, object);
        parent.children.push_back(std::move(object));
    }

    /// Throws unless an object of \p height levels fits below the current depth: the
    /// tree stays within k_max_object_depth, so that whatever walks it recursively (the
    /// parser, the builder, write_scene_xml, the destructors) stays within its stack.
    void check_depth(const Element& e, int height) const {
        if (m_depth + height > k_max_object_depth)
            e.fail(fmt::format("nesting deeper than {} levels", k_max_object_depth));
    }

    void add_id(const Element& e, const std::shared_ptr<const SceneObject>& object) {
        auto [it, added] = m_ids.emplace(object->id, object);
        if (!added)
            e.fail(fmt::format("duplicate id '{}' (first defined at {})", object->id,
                               it->second->where.str()));
    }

    void parse_ref(const Element& e, SceneObject& parent) {
        e.allow({"id", "name"});
        e.require_empty();
        std::string id = e.require("id");
        auto it = m_ids.find(id);
        if (it == m_ids.end())
            e.fail(fmt::format(
                "unknown id '{}' (a <ref> must follow the object it names)", id));
        std::shared_ptr<const SceneObject> target = it->second;
        const int height = m_height.at(target.get());
        check_depth(e, height);
        if (std::optional<std::string> name = e.get("name");
            name && *name != target->name) {
            auto named = std::make_shared<SceneObject>(*target);
            named->name = *name;
            target = std::move(named);
            m_height[target.get()] = height;
        }
        parent.children.push_back(std::move(target));
    }

    void parse_default(const Element& e) {
        e.allow({"name", "value"});
        e.require_empty();
        std::string name = e.require("name");
        if (name.empty()) e.fail("<default> needs a non-empty name");
        m_declared.insert(name);
        m_params.values.emplace(std::move(name), e.require("value"));  // a define wins
    }

    void parse_include(const Element& e, SceneObject& parent) {
        e.allow({"filename"});
        e.require_empty();
        std::filesystem::path path =
            (e.file().dir() / e.require("filename")).lexically_normal();
        if (e.file().depth() >= k_max_include_depth)
            e.fail(
                fmt::format("includes nested deeper than {} levels (an include cycle?)",
                            k_max_include_depth));
        SourceFile included(
            path.string(), path.parent_path(),
            read_text(path,
                      fmt::format("cannot read the included file '{}'", path.string()),
                      e.where().str()),
            e.file().depth() + 1);
        Element root(included, included.root(), m_params);
        if (root.tag() != "scene") return parse_node(included, root.node(), parent);
        root.allow({"version"});
        if (root.has("version")) check_version(root);
        parse_children(included, root.node(), parent);
    }

    void parse_property(const Element& e, SceneObject& parent) {
        Property p{e.require("name"), property_value(e), e.where()};
        if (auto* s = std::get_if<std::string>(&p.value); s && p.name == "filename")
            *s = resolve(e.file(), *s);
        auto same = std::find_if(parent.properties.begin(), parent.properties.end(),
                                 [&](const Property& q) { return q.name == p.name; });
        if (same != parent.properties.end())
            e.fail(fmt::format("duplicate property '{}' (first at {})", p.name,
                               same->where.str()));
        parent.properties.push_back(std::move(p));
    }

    Property::Value property_value(const Element& e) const {
        std::string_view tag = e.tag();
        if (tag == "transform") {
            e.allow({"name"});
            // The first operation as it is: a product with the identity could flip the
            // sign of a zero, and a lone <matrix> (write_scene_xml's) must read back
            // bit for bit.
            std::optional<Matrix4> m;
            for (pugi::xml_node op : e.node().children()) {
                Matrix4 next = transform_operation(Element(e.file(), op, m_params));
                m = m ? Matrix4(next * *m) : next;
            }
            return m.value_or(Matrix4::Identity());
        }
        e.require_empty();
        if (tag == "spectrum") {
            e.allow({"name", "value", "filename"});
            return parse_spectrum(e);
        }
        if (tag == "point" || tag == "vector") {
            e.allow({"name", "value", "x", "y", "z"});
            Eigen::Vector3d v = parse_xyz(e, 0);
            if (tag == "point") return Point3<double>(v[0], v[1], v[2]);
            return Vec3<double>(v[0], v[1], v[2]);
        }
        e.allow({"name", "value"});
        std::string value = e.require("value");
        if (tag == "float") return parse_number(e, value);
        if (tag == "integer") return parse_integer(e, value);
        if (tag == "boolean") return parse_boolean(e, value);
        if (tag == "rgb") return parse_rgb(e, value);
        return value;
    }

    /// A relative \p filename against the directory of \p file, or against the main
    /// scene's when only that exists (see parse_scene_file).
    std::string resolve(const SourceFile& file, const std::string& filename) const {
        std::filesystem::path path(filename);
        if (path.is_absolute()) return filename;
        std::filesystem::path local = (file.dir() / path).lexically_normal();
        std::filesystem::path from_main = (m_main_dir / path).lexically_normal();
        // A name the file system cannot even look up (too long, say) resolves locally,
        // and its reader reports it.
        std::error_code local_error, main_error;
        bool mitsuba_style = file.depth() > 0
                             && !std::filesystem::exists(local, local_error)
                             && std::filesystem::exists(from_main, main_error);
        return (mitsuba_style ? from_main : local).string();
    }

    Params m_params;
    const SceneDefines& m_defines;
    /// The names of the `<default>`s met so far.
    std::set<std::string> m_declared;
    std::filesystem::path m_main_dir;
    std::map<std::string, std::shared_ptr<const SceneObject>> m_ids;
    /// The number of nested objects the parse is inside (0: the scene's contents).
    int m_depth = 0;
    /// Each object's height: 1 plus its children's largest (1 without children).
    std::map<const SceneObject*, int> m_height;
};

}  // namespace

std::shared_ptr<const SceneObject> parse_scene_file(const std::filesystem::path& path,
                                                    const SceneDefines& defines) {
    SourceFile file(path.string(), path.parent_path(),
                    read_text(path, "cannot read the scene file", path.string()), 0);
    return Parser(defines, path.parent_path()).parse_root(file);
}

std::shared_ptr<const SceneObject> parse_scene_string(
    std::string_view text, const std::filesystem::path& base_dir,
    const SceneDefines& defines) {
    SourceFile file("<string>", base_dir, std::string(text), 0);
    return Parser(defines, base_dir).parse_root(file);
}

}  // namespace loom::io
