// The scene IR: SceneObject's typed lookups and its check that everything was used.

#include <algorithm>
#include <array>
#include <climits>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/io/scene/scene_object.h>

namespace loom::io {

std::string SourceLocation::str() const {
    return line > 0 ? fmt::format("{}:{}", file, line) : file;
}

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

}  // namespace loom::io
