#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <climits>
#include <cmath>
#include <numbers>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <pugixml.hpp>

#include <loom/core/error.h>
#include <loom/io/formats/text_scan.h>
#include <loom/io/scene/scene_xml.h>
#include <loom/render/camera.h>

namespace loom::io {

std::string SourceLocation::str() const {
    return line > 0 ? fmt::format("{}:{}", file, line) : file;
}

// ---------------------------------------------------------------------------------------
// SceneObject lookups

namespace {

/// Each alternative of Property::Value, in order, with its article (for messages).
constexpr std::array k_value_names = {"a float",  "an integer", "a boolean",
                                      "a string", "an rgb",     "a point",
                                      "a vector", "a transform"};
static_assert(k_value_names.size() == std::variant_size_v<Property::Value>);

template <typename T>
std::optional<T> exactly(const Property::Value& v) {
    if (const T* x = std::get_if<T>(&v)) return *x;
    return std::nullopt;
}

std::optional<double> as_float(const Property::Value& v) {
    if (const auto* i = std::get_if<long long>(&v)) return double(*i);
    return exactly<double>(v);
}

std::optional<RGB> as_rgb(const Property::Value& v) {
    if (std::optional<double> grey = as_float(v)) return RGB(Float(*grey));
    return exactly<RGB>(v);
}

std::optional<Point3<double>> as_point(const Property::Value& v) {
    if (const auto* d = std::get_if<Vec3<double>>(&v))
        return Point3<double>(d->x, d->y, d->z);
    return exactly<Point3<double>>(v);
}

std::optional<Vec3<double>> as_vector(const Property::Value& v) {
    if (const auto* p = std::get_if<Point3<double>>(&v))
        return Vec3<double>(p->x, p->y, p->z);
    return exactly<Vec3<double>>(v);
}

/// The property \p name of \p obj converted by \p convert, or \p fallback if absent.
template <typename T, typename Convert>
T lookup(const SceneObject& obj, std::string_view name, const std::optional<T>& fallback,
         const char* expected, Convert convert) {
    const Property* p = obj.find(name);
    if (!p) {
        if (fallback) return *fallback;
        throw Error(fmt::format("missing property '{}' of {}", name, obj.label()),
                    obj.where.str());
    }
    if (std::optional<T> value = convert(p->value)) return *value;
    throw Error(fmt::format("property '{}' of {} is {}, expected {}", name, obj.label(),
                            k_value_names[p->value.index()], expected),
                p->where.str());
}

}  // namespace

std::string SceneObject::label() const {
    return category == "scene" ? category : fmt::format("{} '{}'", category, type);
}

const Property* SceneObject::find(std::string_view key) const {
    auto it = std::find_if(properties.begin(), properties.end(),
                           [&](const Property& p) { return p.name == key; });
    if (it == properties.end()) return nullptr;
    it->used = true;
    return &*it;
}

double SceneObject::get_float(std::string_view key,
                              std::optional<double> fallback) const {
    return lookup(*this, key, fallback, "a float", as_float);
}

int SceneObject::get_int(std::string_view key, std::optional<int> fallback) const {
    long long value = lookup(*this, key, std::optional<long long>(fallback), "an integer",
                             exactly<long long>);
    if (value < INT_MIN || value > INT_MAX)
        throw Error(
            fmt::format("integer '{}' of {} is out of range: {}", key, label(), value),
            find(key)->where.str());
    return int(value);
}

bool SceneObject::get_bool(std::string_view key, std::optional<bool> fallback) const {
    return lookup(*this, key, fallback, "a boolean", exactly<bool>);
}

std::string SceneObject::get_string(std::string_view key,
                                    std::optional<std::string> fallback) const {
    return lookup(*this, key, fallback, "a string", exactly<std::string>);
}

RGB SceneObject::get_rgb(std::string_view key, std::optional<RGB> fallback) const {
    return lookup(*this, key, fallback, "an rgb", as_rgb);
}

Point3<double> SceneObject::get_point(std::string_view key,
                                      std::optional<Point3<double>> fallback) const {
    return lookup(*this, key, fallback, "a point", as_point);
}

Vec3<double> SceneObject::get_vector(std::string_view key,
                                     std::optional<Vec3<double>> fallback) const {
    return lookup(*this, key, fallback, "a vector", as_vector);
}

Matrix4 SceneObject::get_transform(std::string_view key,
                                   std::optional<Matrix4> fallback) const {
    return lookup(*this, key, fallback, "a transform", exactly<Matrix4>);
}

std::shared_ptr<const SceneObject> SceneObject::find_child(std::string_view key) const {
    for (const auto& child : children) {
        if (child->name != key) continue;
        m_used_children.insert(child.get());
        return child;
    }
    return nullptr;
}

std::vector<std::shared_ptr<const SceneObject>> SceneObject::children_of(
    std::string_view wanted) const {
    std::vector<std::shared_ptr<const SceneObject>> found;
    for (const auto& child : children) {
        if (child->category != wanted) continue;
        m_used_children.insert(child.get());
        found.push_back(child);
    }
    return found;
}

void SceneObject::check_all_used() const {
    for (const Property& p : properties)
        if (!p.used)
            throw Error(fmt::format("unsupported property '{}' of {}", p.name, label()),
                        p.where.str());
    for (const auto& child : children) {
        bool declaration = category == "scene" && !child->id.empty();
        if (!declaration && !m_used_children.contains(child.get()))
            throw Error(fmt::format("unsupported {} inside {}", child->label(), label()),
                        child->where.str());
    }
}

// ---------------------------------------------------------------------------------------
// Parsing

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
        bool mitsuba_style = file.depth() > 0 && !std::filesystem::exists(local)
                             && std::filesystem::exists(from_main);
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

// ---------------------------------------------------------------------------------------
// Writing

namespace {

/// The attribute value \p text, XML-escaped. Tabs and line breaks become character
/// references, as a literal one would be read as a space. Throws for a `$`, which the
/// parser would take for a parameter.
std::string attribute_value(std::string_view text, const SourceLocation& where) {
    require(
        text.find('$') == std::string_view::npos,
        fmt::format("cannot write '{}': Mitsuba XML has no way to write a '$' in a value",
                    text),
        where.str());
    static constexpr std::array<std::pair<char, std::string_view>, 7> k_escapes = {{
        {'&', "&amp;"},
        {'<', "&lt;"},
        {'>', "&gt;"},
        {'"', "&quot;"},
        {'\t', "&#9;"},
        {'\n', "&#10;"},
        {'\r', "&#13;"},
    }};
    std::string out;
    for (char c : text) {
        auto escape = std::find_if(k_escapes.begin(), k_escapes.end(),
                                   [c](const auto& e) { return e.first == c; });
        if (escape == k_escapes.end())
            out += c;
        else
            out += escape->second;
    }
    return out;
}

/// The shortest text that reads back to \p v (fmt's default for a double).
std::string number(double v) {
    return fmt::format("{}", v);
}

/// An rgb channel: its own shortest text when that, read as a double and rounded to
/// Float as the parser does, gives \p v back, else the exact double's.
std::string channel(Float v) {
    std::string text = fmt::format("{}", v);
    double read = 0;
    std::from_chars(text.data(), text.data() + text.size(), read);
    return Float(read) == v ? text : number(double(v));
}

/// The tag of a property and its value= (a transform's is its `<matrix>`'s).
std::pair<const char*, std::string> tag_and_value(const Property::Value& value) {
    struct Visitor {
        std::pair<const char*, std::string> operator()(double v) const {
            return {"float", number(v)};
        }
        std::pair<const char*, std::string> operator()(long long v) const {
            return {"integer", fmt::format("{}", v)};
        }
        std::pair<const char*, std::string> operator()(bool v) const {
            return {"boolean", v ? "true" : "false"};
        }
        std::pair<const char*, std::string> operator()(const std::string& v) const {
            return {"string", v};
        }
        std::pair<const char*, std::string> operator()(const RGB& v) const {
            return {"rgb", fmt::format("{}, {}, {}", channel(v[0]), channel(v[1]),
                                       channel(v[2]))};
        }
        std::pair<const char*, std::string> operator()(const Point3<double>& v) const {
            return {"point",
                    fmt::format("{}, {}, {}", number(v.x), number(v.y), number(v.z))};
        }
        std::pair<const char*, std::string> operator()(const Vec3<double>& v) const {
            return {"vector",
                    fmt::format("{}, {}, {}", number(v.x), number(v.y), number(v.z))};
        }
        std::pair<const char*, std::string> operator()(const Matrix4& m) const {
            std::vector<std::string> rows;
            for (int i = 0; i < 4; ++i)
                rows.push_back(fmt::format("{} {} {} {}", number(m(i, 0)),
                                           number(m(i, 1)), number(m(i, 2)),
                                           number(m(i, 3))));
            return {"transform", fmt::format("{}", fmt::join(rows, ",  "))};
        }
    };
    return std::visit(Visitor{}, value);
}

/// Whether \p a and \p b differ at most in their names and locations (a named `<ref>`'s
/// copy and its original).
bool same_but_name(const SceneObject& a, const SceneObject& b) {
    auto same_property = [](const Property& p, const Property& q) {
        return p.name == q.name && p.value == q.value;
    };
    return a.category == b.category && a.type == b.type && a.id == b.id
           && std::equal(a.properties.begin(), a.properties.end(), b.properties.begin(),
                         b.properties.end(), same_property)
           && a.children == b.children;
}

/// write_scene_xml: a first pass over the tree finds the objects to write as `<ref>`s
/// and the ids they need, the second writes the text.
class Writer {
public:
    explicit Writer(const SceneObject& root) : m_root(root) {
        plan(root);
        for (const SceneObject* object : m_unnamed_shared) {
            std::string& id = m_new_ids[object];
            for (int n = 1; id.empty() || m_declared.contains(id); ++n)
                id = fmt::format("{}_{}", object->category, n);
            m_declared.emplace(id, object);
        }
    }

    std::string write() && {
        m_out = "<scene version=\"3.0.0\">\n";
        write_contents(m_root, 1);
        m_out += "</scene>\n";
        return std::move(m_out);
    }

private:
    void plan(const SceneObject& parent) {
        for (const auto& child : parent.children) {
            const SceneObject* object = child.get();
            if (!m_planned.insert(object).second) {
                if (object->id.empty() && m_new_ids.emplace(object, "").second)
                    m_unnamed_shared.push_back(object);  // its id comes after the pass
                continue;
            }
            if (!object->id.empty()) {
                auto [first, added] = m_declared.emplace(object->id, object);
                if (!added) {
                    require(same_but_name(*first->second, *object),
                            fmt::format("two different objects have the id '{}' (the "
                                        "first at {})",
                                        object->id, first->second->where.str()),
                            object->where.str());
                    m_copies.insert(object);
                    continue;
                }
            }
            plan(*object);
        }
    }

    const std::string& id_of(const SceneObject& object) const {
        auto it = m_new_ids.find(&object);
        return it == m_new_ids.end() ? object.id : it->second;
    }

    void write_contents(const SceneObject& object, int depth) {
        for (const Property& p : object.properties) write_property(p, depth);
        for (const auto& child : object.children) write_object(*child, depth);
    }

    void write_property(const Property& p, int depth) {
        std::string name = attribute_value(p.name, p.where);
        auto [tag, value] = tag_and_value(p.value);
        value = attribute_value(value, p.where);
        indent(depth);
        if (std::holds_alternative<Matrix4>(p.value))
            m_out += fmt::format("<{0} name=\"{1}\"><matrix value=\"{2}\"/></{0}>\n", tag,
                                 name, value);
        else
            m_out += fmt::format("<{} name=\"{}\" value=\"{}\"/>\n", tag, name, value);
    }

    void write_object(const SceneObject& object, int depth) {
        const std::string& id = id_of(object);
        indent(depth);
        if (m_copies.contains(&object) || !m_written.insert(&object).second) {
            m_out += "<ref";
            if (!object.name.empty()) attribute("name", object.name, object.where);
            attribute("id", id, object.where);
            m_out += "/>\n";
            return;
        }
        m_out += "<" + object.category;
        attribute("type", object.type, object.where);
        if (!id.empty()) attribute("id", id, object.where);
        if (!object.name.empty()) attribute("name", object.name, object.where);
        if (object.properties.empty() && object.children.empty()) {
            m_out += "/>\n";
            return;
        }
        m_out += ">\n";
        write_contents(object, depth + 1);
        indent(depth);
        m_out += "</" + object.category + ">\n";
    }

    void attribute(const char* key, std::string_view value, const SourceLocation& where) {
        m_out += fmt::format(" {}=\"{}\"", key, attribute_value(value, where));
    }

    void indent(int depth) { m_out.append(std::size_t(4 * depth), ' '); }

    const SceneObject& m_root;
    std::set<const SceneObject*> m_planned, m_written;
    /// Named copies of an object with the same id, written as a `<ref name= id=>`.
    std::set<const SceneObject*> m_copies;
    /// The first object with each id, given or new.
    std::map<std::string, const SceneObject*> m_declared;
    /// Objects that appear more than once without an id, in order, and their new ids.
    std::vector<const SceneObject*> m_unnamed_shared;
    std::map<const SceneObject*, std::string> m_new_ids;
    std::string m_out;
};

}  // namespace

std::string write_scene_xml(const SceneObject& root) {
    return Writer(root).write();
}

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
