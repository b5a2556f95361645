// write_scene_xml: the scene IR back to Mitsuba 3 XML that parses to the same tree.

#include <algorithm>
#include <array>
#include <charconv>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <loom/core/error.h>
#include <loom/io/scene/scene_xml.h>

namespace loom::io {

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

}  // namespace loom::io
