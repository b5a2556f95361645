#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/io/formats/mesh_file.h>
#include <loom/io/formats/text_scan.h>

namespace loom::io {

using render::TriangleMesh;

namespace {

using detail::fail_at;
using detail::finite_float;
using detail::Lines;
using detail::lower;
using detail::read_file;
using detail::split_words;
using detail::to_number;

// ---------------------------------------------------------------------------------------
// OBJ

/// Indices of a face corner's position, uv and normal (0-based; -1: absent).
struct Corner {
    std::int64_t v = -1, vt = -1, vn = -1;
    bool operator==(const Corner&) const = default;
};

struct CornerHash {
    std::size_t operator()(const Corner& c) const {
        const std::hash<std::int64_t> h;
        return (h(c.v) * 1000003u ^ h(c.vt)) * 1000003u ^ h(c.vn);
    }
};

class ObjReader {
public:
    explicit ObjReader(std::string file) : m_file(std::move(file)) {}

    TriangleMesh read(std::string_view text) {
        Lines lines(text);
        while (std::optional<std::string_view> line = lines.next()) {
            m_line = lines.number();
            statement(split_words(line->substr(0, line->find('#'))));
        }
        if (m_mesh.triangles.empty()) throw Error("the file has no faces", m_file);
        return std::move(m_mesh);
    }

private:
    using Words = std::span<const std::string_view>;

    [[noreturn]] void fail(const std::string& what) const {
        fail_at(m_file, m_line, what);
    }

    void statement(const std::vector<std::string_view>& words) {
        if (words.empty()) return;
        const std::string_view key = words[0];
        const Words args = Words(words).subspan(1);
        if (key == "v")
            vertex(args);
        else if (key == "vt")
            tex_coord(args);
        else if (key == "vn")
            normal(args);
        else if (key == "f")
            face(args);
        else if (!ignored(key))
            fail(fmt::format("unsupported OBJ statement '{}'", key));
    }

    /// Grouping, smoothing, material and non-polygon statements a mesh does without.
    static bool ignored(std::string_view key) {
        constexpr std::array<std::string_view, 8> keys = {"g",      "o", "s", "usemtl",
                                                          "mtllib", "l", "p", "mg"};
        return std::find(keys.begin(), keys.end(), key) != keys.end();
    }

    /// \p word as a finite float.
    float number(std::string_view word) const {
        return finite_float(word, m_file, m_line);
    }

    void vertex(Words args) {
        // x y z, x y z w (rational weight), x y z r g b (vertex colour extension).
        if (args.size() != 3 && args.size() != 4 && args.size() != 6)
            fail(fmt::format("'v' takes x y z, x y z w or x y z r g b; found {} values",
                             args.size()));
        for (std::string_view a : args.subspan(3)) number(a);
        m_positions.push_back({number(args[0]), number(args[1]), number(args[2])});
    }

    void tex_coord(Words args) {
        if (args.empty() || args.size() > 3)
            fail(fmt::format("'vt' takes u [v [w]]; found {} values", args.size()));
        if (args.size() == 3) number(args[2]);
        m_uvs.push_back({number(args[0]), args.size() > 1 ? number(args[1]) : 0.f});
    }

    void normal(Words args) {
        if (args.size() != 3)
            fail(fmt::format("'vn' takes x y z; found {} values", args.size()));
        m_normals.push_back({number(args[0]), number(args[1]), number(args[2])});
    }

    void face(Words args) {
        if (args.size() < 3)
            fail(fmt::format("a face needs at least 3 corners, found {}", args.size()));
        std::vector<std::uint32_t> corners;
        for (std::string_view word : args) corners.push_back(vertex_of(corner(word)));
        // A fan around the first corner.
        for (std::size_t k = 1; k + 1 < corners.size(); ++k)
            m_mesh.triangles.push_back({corners[0], corners[k], corners[k + 1]});
    }

    /// A corner `v`, `v/vt`, `v//vn` or `v/vt/vn`, resolved to 0-based indices.
    Corner corner(std::string_view word) {
        std::array<std::string_view, 3> part;
        std::size_t parts = 0, begin = 0;
        for (;;) {
            if (parts == part.size()) fail(fmt::format("malformed corner '{}'", word));
            const std::size_t slash = word.find('/', begin);
            part[parts++] = word.substr(begin, slash - begin);
            if (slash == std::string_view::npos) break;
            begin = slash + 1;
        }
        // Empty parts are allowed only as the vt of v//vn.
        if (part[0].empty() || (parts == 2 && part[1].empty())
            || (parts == 3 && part[2].empty()))
            fail(fmt::format("malformed corner '{}'", word));
        Corner c;
        c.v = resolve(part[0], m_positions.size(), "position");
        if (parts > 1 && !part[1].empty())
            c.vt = resolve(part[1], m_uvs.size(), "texture coordinate");
        if (parts > 2) c.vn = resolve(part[2], m_normals.size(), "normal");
        same_attributes(c, word);
        return c;
    }

    /// A 1-based or negative (relative) OBJ index into \p count elements, 0-based.
    std::int64_t resolve(std::string_view word, std::size_t count,
                         const char* kind) const {
        const std::optional<std::int64_t> i = to_number<std::int64_t>(word);
        if (!i) fail(fmt::format("expected a {} index, found '{}'", kind, word));
        const std::int64_t n = std::int64_t(count);
        const std::int64_t index = *i > 0 ? *i - 1 : n + *i;
        if (*i == 0 || index < 0 || index >= n)
            fail(fmt::format("{} index {} is out of range: {} defined so far", kind, *i,
                             n));
        return index;
    }

    /// Uvs and normals are per vertex, on all vertices or on none.
    void same_attributes(const Corner& c, std::string_view word) {
        const bool vt = c.vt >= 0, vn = c.vn >= 0;
        if (!m_first) m_first = c;
        const bool first_vt = m_first->vt >= 0, first_vn = m_first->vn >= 0;
        if (vt != first_vt || vn != first_vn)
            fail(fmt::format(
                "corner '{}' {} a {}, unlike the first corner of the file (a mesh has "
                "them on every vertex or on none)",
                word, vt != first_vt ? (vt ? "has" : "lacks") : (vn ? "has" : "lacks"),
                vt != first_vt ? "texture coordinate" : "normal"));
    }

    /// The mesh vertex of a distinct (v, vt, vn) triple.
    std::uint32_t vertex_of(const Corner& c) {
        auto [it, added] = m_index.try_emplace(c, std::uint32_t(m_mesh.positions.size()));
        if (added) {
            m_mesh.positions.push_back(m_positions[std::size_t(c.v)]);
            if (c.vt >= 0) m_mesh.uvs.push_back(m_uvs[std::size_t(c.vt)]);
            if (c.vn >= 0) m_mesh.normals.push_back(m_normals[std::size_t(c.vn)]);
        }
        return it->second;
    }

    std::string m_file;
    int m_line = 0;
    std::vector<Point3<float>> m_positions;
    std::vector<Point2<float>> m_uvs;
    std::vector<Normal3<float>> m_normals;
    std::optional<Corner> m_first;
    std::unordered_map<Corner, std::uint32_t, CornerHash> m_index;
    TriangleMesh m_mesh;
};

// ---------------------------------------------------------------------------------------
// PLY header

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

std::optional<PlyType> ply_type(std::string_view name) {
    using enum PlyType;
    constexpr std::array<std::pair<std::string_view, PlyType>, 16> names = {{
        {"char", Int8},
        {"int8", Int8},
        {"uchar", UInt8},
        {"uint8", UInt8},
        {"short", Int16},
        {"int16", Int16},
        {"ushort", UInt16},
        {"uint16", UInt16},
        {"int", Int32},
        {"int32", Int32},
        {"uint", UInt32},
        {"uint32", UInt32},
        {"float", Float32},
        {"float32", Float32},
        {"double", Float64},
        {"float64", Float64},
    }};
    for (const auto& [n, t] : names)
        if (n == name) return t;
    return std::nullopt;
}

std::size_t byte_size(PlyType t) {
    constexpr std::array<std::size_t, 8> sizes = {1, 1, 2, 2, 4, 4, 4, 8};
    return sizes[std::size_t(t)];
}

bool is_integer(PlyType t) {
    return t != PlyType::Float32 && t != PlyType::Float64;
}

struct PlyProperty {
    std::string name;
    PlyType type = PlyType::Float32;    ///< the value's type, or a list's item type
    std::optional<PlyType> count_type;  ///< set for a list: the type of its length
};

struct PlyElement {
    std::string name;
    std::uint64_t count = 0;
    std::vector<PlyProperty> properties;

    /// Index of the first property called one of \p names, or -1.
    int find(std::initializer_list<std::string_view> names) const {
        for (std::size_t k = 0; k < properties.size(); ++k)
            for (std::string_view n : names)
                if (properties[k].name == n) return int(k);
        return -1;
    }
};

enum class PlyFormat { Ascii, LittleEndian, BigEndian };

struct PlyHeader {
    PlyFormat format = PlyFormat::Ascii;
    std::vector<PlyElement> elements;
};

PlyFormat ply_format(const std::vector<std::string_view>& words, const std::string& file,
                     int line) {
    if (words.size() == 3 && words[2] == "1.0") {
        if (words[1] == "ascii") return PlyFormat::Ascii;
        if (words[1] == "binary_little_endian") return PlyFormat::LittleEndian;
        if (words[1] == "binary_big_endian") return PlyFormat::BigEndian;
    }
    fail_at(file, line,
            "expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
}

PlyElement ply_element(const std::vector<std::string_view>& words,
                       const std::string& file, int line) {
    const std::optional<std::uint64_t> count =
        words.size() == 3 ? to_number<std::uint64_t>(words[2]) : std::nullopt;
    if (!count) fail_at(file, line, "expected 'element <name> <count>'");
    return {std::string(words[1]), *count, {}};
}

PlyType known_type(std::string_view name, const std::string& file, int line) {
    const std::optional<PlyType> t = ply_type(name);
    if (!t) fail_at(file, line, fmt::format("unknown PLY property type '{}'", name));
    return *t;
}

PlyProperty ply_property(const std::vector<std::string_view>& words,
                         const std::string& file, int line) {
    if (words.size() == 3)
        return {std::string(words[2]), known_type(words[1], file, line), std::nullopt};
    if (words.size() != 5 || words[1] != "list")
        fail_at(file, line,
                "expected 'property <type> <name>' or 'property list <count type> <item "
                "type> <name>'");
    const PlyType count_type = known_type(words[2], file, line);
    if (!is_integer(count_type))
        fail_at(file, line, fmt::format("a list length cannot be a {}", words[2]));
    return {std::string(words[4]), known_type(words[3], file, line), count_type};
}

/// Reads the header up to and including end_header from \p lines.
PlyHeader read_ply_header(Lines& lines, const std::string& file) {
    std::optional<std::string_view> line = lines.next();
    if (!line || *line != "ply")
        fail_at(file, 1, "not a PLY file: the first line must be 'ply'");
    PlyHeader header;
    bool has_format = false;
    while ((line = lines.next())) {
        const std::vector<std::string_view> words = split_words(*line);
        const int n = lines.number();
        if (words.empty() || words[0] == "comment" || words[0] == "obj_info") continue;
        if (words[0] == "end_header") {
            if (!has_format) fail_at(file, n, "the header has no 'format' line");
            return header;
        }
        if (words[0] == "format") {
            header.format = ply_format(words, file, n);
            has_format = true;
        } else if (words[0] == "element") {
            header.elements.push_back(ply_element(words, file, n));
        } else if (words[0] == "property") {
            if (header.elements.empty())
                fail_at(file, n, "a property before the first element");
            header.elements.back().properties.push_back(ply_property(words, file, n));
        } else {
            fail_at(file, n, fmt::format("unknown PLY header line '{}'", *line));
        }
    }
    fail_at(file, lines.number(), "the header has no 'end_header' line");
}

// ---------------------------------------------------------------------------------------
// PLY body

template <typename T>
T load(const char* p, bool swap) {
    std::array<char, sizeof(T)> bytes;
    std::memcpy(bytes.data(), p, sizeof(T));
    if (swap) std::reverse(bytes.begin(), bytes.end());
    return std::bit_cast<T>(bytes);
}

double decode(const char* p, PlyType type, bool swap) {
    switch (type) {
        case PlyType::Int8:
            return load<std::int8_t>(p, swap);
        case PlyType::UInt8:
            return load<std::uint8_t>(p, swap);
        case PlyType::Int16:
            return load<std::int16_t>(p, swap);
        case PlyType::UInt16:
            return load<std::uint16_t>(p, swap);
        case PlyType::Int32:
            return load<std::int32_t>(p, swap);
        case PlyType::UInt32:
            return load<std::uint32_t>(p, swap);
        case PlyType::Float32:
            return load<float>(p, swap);
        case PlyType::Float64:
            return load<double>(p, swap);
    }
    return 0;
}

bool fits(PlyType type, double v) {
    constexpr std::array<std::pair<double, double>, 6> limits = {{
        {-128, 127},
        {0, 255},
        {-32768, 32767},
        {0, 65535},
        {-2147483648.0, 2147483647.0},
        {0, 4294967295.0},
    }};
    const auto [lo, hi] = limits[std::size_t(type)];
    return v >= lo && v <= hi;
}

/// The values of a PLY body, one element instance at a time: ascii (one line per
/// instance) or binary of either byte order.
class PlyBody {
public:
    PlyBody(const PlyHeader& header, const Lines& lines, std::string file)
        : m_format(header.format),
          m_lines(lines),
          m_bytes(lines.rest()),
          m_file(std::move(file)) {
        check_counts(header);
    }

    /// Starts instance \p index of \p element.
    void begin(const PlyElement& element, std::uint64_t index) {
        m_element = &element;
        m_index = index;
        if (m_format != PlyFormat::Ascii) return;
        std::optional<std::string_view> line;
        do line = m_lines.next();
        while (line && split_words(*line).empty());
        if (!line) fail_truncated();
        m_words = split_words(*line);
        m_word = 0;
    }

    /// The next value, of \p type.
    double value(PlyType type) {
        if (m_format == PlyFormat::Ascii) return ascii_value(type);
        const std::size_t n = byte_size(type);
        if (m_bytes.size() - m_pos < n) fail_truncated();
        const bool big = m_format == PlyFormat::BigEndian;
        const double v = decode(m_bytes.data() + m_pos, type,
                                big != (std::endian::native == std::endian::big));
        m_pos += n;
        return v;
    }

    /// Ends the instance begun last.
    void end() {
        if (m_format == PlyFormat::Ascii && m_word < m_words.size())
            fail(fmt::format("more values than element '{}' has properties",
                             m_element->name));
    }

    /// Fails unless everything was read.
    void finish() {
        if (m_format != PlyFormat::Ascii) {
            if (m_pos != m_bytes.size())
                fail(fmt::format("{} bytes after the last element",
                                 m_bytes.size() - m_pos));
            return;
        }
        while (std::optional<std::string_view> line = m_lines.next())
            if (!split_words(*line).empty()) fail("data after the last element");
    }

    /// Throws Error at file:line (ascii) or naming the file and element (binary).
    [[noreturn]] void fail(const std::string& what) const {
        if (m_format == PlyFormat::Ascii) fail_at(m_file, m_lines.number(), what);
        if (!m_element) throw Error(what, m_file);
        throw Error(fmt::format("{} ({} {} of {})", what, m_element->name, m_index,
                                m_element->count),
                    m_file);
    }

private:
    double ascii_value(PlyType type) {
        if (m_word == m_words.size())
            fail(fmt::format("fewer values than element '{}' has properties",
                             m_element->name));
        const std::string_view word = m_words[m_word++];
        std::optional<double> v = to_number<double>(word);
        if (is_integer(type)) {
            const std::optional<std::int64_t> i = to_number<std::int64_t>(word);
            v = i ? std::optional<double>(double(*i)) : std::nullopt;
        }
        if (!v || (is_integer(type) && !fits(type, *v)))
            fail(fmt::format("expected a {}, found '{}'",
                             is_integer(type) ? "PLY integer of its type" : "number",
                             word));
        return *v;
    }

    [[noreturn]] void fail_truncated() const { fail("the file ends early (truncated?)"); }

    /// Rejects a header that promises more instances than the body can hold, before
    /// anything is allocated for them: an ascii instance takes a line, a binary one at
    /// least its scalars and list lengths.
    void check_counts(const PlyHeader& header) const {
        std::uint64_t room =
            m_format == PlyFormat::Ascii
                ? std::uint64_t(std::count(m_bytes.begin(), m_bytes.end(), '\n')) + 1
                : m_bytes.size();
        for (const PlyElement& e : header.elements) {
            if (e.count == 0) continue;
            if (e.properties.empty())
                throw Error(fmt::format("element '{}' has no properties", e.name),
                            m_file);
            std::uint64_t unit = 1;
            if (m_format != PlyFormat::Ascii) {
                unit = 0;
                for (const PlyProperty& p : e.properties)
                    unit += byte_size(p.count_type.value_or(p.type));
            }
            if (e.count > room / unit)
                throw Error(fmt::format("the header promises {} '{}' elements, more than "
                                        "the rest of the file can hold ({} {})",
                                        e.count, e.name, room,
                                        m_format == PlyFormat::Ascii ? "lines" : "bytes"),
                            m_file);
            room -= e.count * unit;
        }
    }

    PlyFormat m_format;
    Lines m_lines;
    std::string_view m_bytes;
    std::size_t m_pos = 0;
    std::string m_file;
    const PlyElement* m_element = nullptr;
    std::uint64_t m_index = 0;
    std::vector<std::string_view> m_words;
    std::size_t m_word = 0;
};

/// Reads one instance of \p element: scalar property k into values[k], the items of
/// list property \p list (if >= 0) into \p items; other lists are skipped.
void read_instance(PlyBody& body, const PlyElement& element, std::uint64_t index,
                   std::vector<double>& values, int list, std::vector<double>& items) {
    body.begin(element, index);
    values.assign(element.properties.size(), 0);
    items.clear();
    for (std::size_t k = 0; k < element.properties.size(); ++k) {
        const PlyProperty& p = element.properties[k];
        if (!p.count_type) {
            values[k] = body.value(p.type);
            continue;
        }
        const double n = body.value(*p.count_type);
        if (n < 0) body.fail(fmt::format("list '{}' has length {}", p.name, n));
        for (double i = 0; i < n; ++i) {
            const double v = body.value(p.type);
            if (int(k) == list) items.push_back(v);
        }
    }
    body.end();
}

// ---------------------------------------------------------------------------------------
// PLY mesh

/// Property indices of what a mesh vertex takes from a PLY vertex (-1: absent).
struct VertexLayout {
    std::array<int, 3> position{-1, -1, -1}, normal{-1, -1, -1};
    std::array<int, 2> uv{-1, -1};
};

VertexLayout vertex_layout(const PlyElement& v, const std::string& file) {
    VertexLayout layout{{v.find({"x"}), v.find({"y"}), v.find({"z"})},
                        {v.find({"nx"}), v.find({"ny"}), v.find({"nz"})},
                        {v.find({"u", "s", "texture_u", "texture_s"}),
                         v.find({"v", "t", "texture_v", "texture_t"})}};
    auto scalar = [&](int k) { return k >= 0 && !v.properties[k].count_type; };
    if (!std::ranges::all_of(layout.position, scalar))
        throw Error("element vertex needs scalar properties x, y and z", file);
    if (std::ranges::any_of(layout.normal, scalar)
        && !std::ranges::all_of(layout.normal, scalar))
        throw Error("element vertex has some of nx, ny, nz but not all three", file);
    if (std::ranges::any_of(layout.uv, scalar) && !std::ranges::all_of(layout.uv, scalar))
        throw Error("element vertex has one texture coordinate but not the other", file);
    if (!scalar(layout.normal[0])) layout.normal = {-1, -1, -1};
    if (!scalar(layout.uv[0])) layout.uv = {-1, -1};
    return layout;
}

void read_ply_vertices(PlyBody& body, const PlyElement& element, const std::string& file,
                       TriangleMesh& mesh) {
    const VertexLayout layout = vertex_layout(element, file);
    std::vector<double> values, items;
    mesh.positions.reserve(element.count);
    for (std::uint64_t i = 0; i < element.count; ++i) {
        read_instance(body, element, i, values, -1, items);
        auto get = [&](int k) {
            const double v = values[std::size_t(k)];
            const std::string& name = element.properties[std::size_t(k)].name;
            if (!std::isfinite(float(v)))
                body.fail(fmt::format("vertex {} has a NaN or infinite {}", i, name));
            try {
                return float(detail::bounded(v, fmt::format("{} = {:g}", name, v), {}));
            } catch (const Error& e) {
                body.fail(fmt::format("vertex {}: {}", i, e.message()));
            }
        };
        const auto [x, y, z] = layout.position;
        mesh.positions.push_back({get(x), get(y), get(z)});
        if (const auto [nx, ny, nz] = layout.normal; nx >= 0)
            mesh.normals.push_back({get(nx), get(ny), get(nz)});
        if (const auto [u, v] = layout.uv; u >= 0) mesh.uvs.push_back({get(u), get(v)});
    }
}

void read_ply_faces(PlyBody& body, const PlyElement& element, std::uint64_t vertex_count,
                    const std::string& file, TriangleMesh& mesh) {
    const int list = element.find({"vertex_indices", "vertex_index"});
    if (list < 0 || !element.properties[std::size_t(list)].count_type
        || !is_integer(element.properties[std::size_t(list)].type))
        throw Error("element face needs an integer list vertex_indices", file);
    std::vector<double> values, corners;
    for (std::uint64_t i = 0; i < element.count; ++i) {
        read_instance(body, element, i, values, list, corners);
        if (corners.size() < 3)
            body.fail(fmt::format("face {} has {} corners; a face needs at least 3", i,
                                  corners.size()));
        for (double c : corners)
            if (c < 0 || c >= double(vertex_count))
                body.fail(fmt::format("face {} refers to vertex {}; there are {}", i, c,
                                      vertex_count));
        // A fan around the first corner.
        for (std::size_t k = 1; k + 1 < corners.size(); ++k)
            mesh.triangles.push_back({std::uint32_t(corners[0]),
                                      std::uint32_t(corners[k]),
                                      std::uint32_t(corners[k + 1])});
    }
}

TriangleMesh read_ply(const std::string& file, std::string_view text) {
    Lines lines(text);
    const PlyHeader header = read_ply_header(lines, file);
    const auto vertex =
        std::find_if(header.elements.begin(), header.elements.end(),
                     [](const PlyElement& e) { return e.name == "vertex"; });
    if (vertex == header.elements.end()) throw Error("no element vertex", file);
    if (vertex->count > std::numeric_limits<std::uint32_t>::max())
        throw Error(fmt::format("{} vertices are more than 32-bit indices can address",
                                vertex->count),
                    file);
    PlyBody body(header, lines, file);
    TriangleMesh mesh;
    std::vector<double> values, items;
    for (const PlyElement& e : header.elements) {
        if (e.name == "vertex")
            read_ply_vertices(body, e, file, mesh);
        else if (e.name == "face")
            read_ply_faces(body, e, vertex->count, file, mesh);
        else
            for (std::uint64_t i = 0; i < e.count; ++i)
                read_instance(body, e, i, values, -1, items);
    }
    body.finish();
    if (mesh.triangles.empty()) throw Error("the file has no faces", file);
    return mesh;
}

}  // namespace

TriangleMesh read_mesh_file(const std::filesystem::path& path) {
    const std::string ext = lower(path.extension().string());
    if (ext == ".obj") return ObjReader(path.string()).read(read_file(path));
    if (ext == ".ply") return read_ply(path.string(), read_file(path));
    throw Error(fmt::format("unknown mesh extension '{}': expected .obj or .ply", ext),
                path.string());
}

}  // namespace loom::io
