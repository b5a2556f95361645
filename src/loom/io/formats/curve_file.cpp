#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <loom/core/error.h>
#include <loom/io/formats/curve_file.h>
#include <loom/io/formats/text_scan.h>

namespace loom::io {

using render::CurveBasis;
using render::CurveSet;

namespace {

using detail::fail_at;
using detail::finite_float;
using detail::Lines;
using detail::read_file;
using detail::split_words;

// ---------------------------------------------------------------------------------------
// Mitsuba 3 curve text
//
// Checked against mitsuba3 src/shapes/bsplinecurve.cpp and linearcurve.cpp (whose
// plugin docs say: "The file from which curves are loaded defines a single control point
// per line using four real numbers. The first three encode the position and the last
// one is the radius of the control point. [...] Empty lines between control points are
// used to indicate the beginning of a new curve."). Their parser skips " \t\r" before
// testing for an empty line, so a whitespace-only line ends a curve too, and it throws
// for a B-spline of fewer than 4 points (linear: 2) and for non-finite values. Mitsuba
// ignores what follows the fourth number; Loom rejects it, so that a file with another
// layout cannot be misread.

/// Strands of control points as they are read, line by line.
class CurveTextReader {
public:
    CurveTextReader(std::string file, CurveBasis basis)
        : m_file(std::move(file)), m_min_points(basis == CurveBasis::Bspline ? 4 : 2) {
        m_curves.basis = basis;
    }

    /// Takes line \p line_number of the file.
    void line(std::string_view text, int line_number) {
        m_line = line_number;
        // Split at spaces, tabs and carriage returns, as Mitsuba skips " \t\r".
        const std::vector<std::string_view> words = split_words(text, " \t\r");
        if (words.empty()) return end_strand();
        if (words.size() != 4)
            fail(fmt::format("expected a control point 'x y z radius', found {} values",
                             words.size()));
        if (!m_in_strand) begin_strand();
        m_curves.points.push_back({number(words[0]), number(words[1]), number(words[2])});
        const float radius = number(words[3]);
        if (radius < 0) fail(fmt::format("the radius {} is negative", words[3]));
        m_curves.radii.push_back(radius);
    }

    CurveSet finish() {
        end_strand();
        if (m_curves.points.empty())
            throw Error("the file has no control points", m_file);
        return std::move(m_curves);
    }

private:
    [[noreturn]] void fail(const std::string& what) const {
        fail_at(m_file, m_line, what);
    }

    /// \p word as a finite float.
    float number(std::string_view word) const {
        return finite_float(word, m_file, m_line);
    }

    void begin_strand() {
        m_curves.strand_begin.push_back(std::uint32_t(m_curves.points.size()));
        m_strand_line = m_line;
        m_in_strand = true;
    }

    void end_strand() {
        if (!m_in_strand) return;
        m_in_strand = false;
        const std::size_t n = m_curves.points.size() - m_curves.strand_begin.back();
        if (n < m_min_points)
            fail_at(m_file, m_strand_line,
                    fmt::format(
                        "the curve starting here has {} control points; a {} "
                        "curve needs at least {}",
                        n, m_curves.basis == CurveBasis::Bspline ? "B-spline" : "linear",
                        m_min_points));
    }

    std::string m_file;
    std::size_t m_min_points;
    CurveSet m_curves;
    int m_line = 0, m_strand_line = 0;
    bool m_in_strand = false;
};

// ---------------------------------------------------------------------------------------
// Cem Yuksel's .hair

/// Bits of the header's array field: which arrays follow the header.
enum HairArray : std::uint32_t {
    Segments = 1,
    Points = 2,
    Thickness = 4,
    Transparency = 8,
    Colors = 16,
};

constexpr std::size_t k_hair_header_bytes = 128;

struct HairHeader {
    std::uint32_t strands = 0, points = 0, arrays = 0, default_segments = 0;
    float default_thickness = 0;
};

/// A little-endian value at \p p.
template <typename T>
T load_le(const char* p) {
    std::array<char, sizeof(T)> bytes;
    std::memcpy(bytes.data(), p, sizeof(T));
    if constexpr (std::endian::native == std::endian::big)
        std::reverse(bytes.begin(), bytes.end());
    return std::bit_cast<T>(bytes);
}

HairHeader hair_header(std::string_view bytes, const std::string& file) {
    if (bytes.size() < k_hair_header_bytes)
        throw Error(fmt::format("{} bytes are too few for the 128-byte .hair header",
                                bytes.size()),
                    file);
    if (bytes.substr(0, 4) != "HAIR")
        throw Error("not a .hair file: it does not start with \"HAIR\"", file);
    const char* p = bytes.data();
    HairHeader h{load_le<std::uint32_t>(p + 4), load_le<std::uint32_t>(p + 8),
                 load_le<std::uint32_t>(p + 12), load_le<std::uint32_t>(p + 16),
                 load_le<float>(p + 20)};
    if (h.arrays & ~std::uint32_t(31))
        throw Error(fmt::format("unknown array bits 0x{:x} in the header", h.arrays),
                    file);
    if (!(h.arrays & Points)) throw Error("the file has no points array", file);
    return h;
}

/// The file size the header's arrays add up to.
std::uint64_t hair_file_size(const HairHeader& h) {
    std::uint64_t floats_per_point = 3;  // the points array, which hair_header requires
    if (h.arrays & Thickness) floats_per_point += 1;
    if (h.arrays & Transparency) floats_per_point += 1;
    if (h.arrays & Colors) floats_per_point += 3;
    return k_hair_header_bytes + (h.arrays & Segments ? 2 * std::uint64_t(h.strands) : 0)
           + 4 * floats_per_point * h.points;
}

/// Points per strand, from the segments array or the header's default; they must add up
/// to the point count, which is checked before the list is allocated (a strand has at
/// least one point, so there are no more strands than points).
std::vector<std::uint32_t> strand_sizes(const HairHeader& h, const char* segments,
                                        const std::string& file) {
    auto size = [&](std::size_t i) {
        return segments ? load_le<std::uint16_t>(segments + 2 * i) + std::uint64_t(1)
                        : h.default_segments + std::uint64_t(1);
    };
    std::uint64_t total = 0;
    if (segments)
        for (std::size_t i = 0; i < h.strands; ++i) total += size(i);
    else
        total = h.strands * (h.default_segments + std::uint64_t(1));
    if (total != h.points)
        throw Error(
            fmt::format("the strands have {} points in all but the header says {}", total,
                        h.points),
            file);
    std::vector<std::uint32_t> sizes(h.strands);
    for (std::size_t i = 0; i < sizes.size(); ++i) sizes[i] = std::uint32_t(size(i));
    return sizes;
}

/// The radius of every point when the file has no thickness array.
float uniform_radius(const HairHeader& h, std::optional<float> default_radius,
                     const std::string& file) {
    if (default_radius) {
        if (!(std::isfinite(*default_radius) && *default_radius > 0))
            throw Error(fmt::format("the default radius {} is not positive and finite",
                                    *default_radius),
                        file);
        return *default_radius;
    }
    if (!(std::isfinite(h.default_thickness) && h.default_thickness > 0))
        throw Error(fmt::format("the header's default thickness {} is not positive and "
                                "finite; give a default radius",
                                h.default_thickness),
                    file);
    detail::bounded(
        h.default_thickness,
        fmt::format("the header's default thickness {:g}", h.default_thickness), file);
    return h.default_thickness / 2;
}

}  // namespace

CurveSet read_curve_file(const std::filesystem::path& path, CurveBasis basis) {
    const std::string text = read_file(path);
    CurveTextReader reader(path.string(), basis);
    Lines lines(text);
    while (const std::optional<std::string_view> line = lines.next())
        reader.line(*line, lines.number());
    return reader.finish();
}

CurveSet read_hair_file(const std::filesystem::path& path,
                        std::optional<float> default_radius) {
    const std::string file = path.string();
    const std::string bytes = read_file(path);
    const HairHeader h = hair_header(bytes, file);
    // The size check comes before anything is allocated from the header's counts.
    if (const std::uint64_t size = hair_file_size(h); size != bytes.size())
        throw Error(fmt::format("the header's arrays take {} bytes but the file has {} "
                                "({})",
                                size, bytes.size(),
                                size > bytes.size() ? "truncated" : "trailing data"),
                    file);
    const char* segments =
        h.arrays & Segments ? bytes.data() + k_hair_header_bytes : nullptr;
    const char* points =
        bytes.data() + k_hair_header_bytes + (segments ? 2 * std::size_t(h.strands) : 0);
    const char* thickness =
        h.arrays & Thickness ? points + 12 * std::size_t(h.points) : nullptr;
    const float radius = thickness ? 0 : uniform_radius(h, default_radius, file);

    CurveSet curves;
    curves.basis = CurveBasis::Linear;
    std::size_t first = 0, dropped = 0;
    for (std::uint32_t n : strand_sizes(h, segments, file)) {
        if (n < 2) {
            first += n;
            ++dropped;
            continue;
        }
        curves.strand_begin.push_back(std::uint32_t(curves.points.size()));
        for (std::size_t k = first; k < first + n; ++k) {
            const Point3<float> p{load_le<float>(points + 12 * k),
                                  load_le<float>(points + 12 * k + 4),
                                  load_le<float>(points + 12 * k + 8)};
            if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)))
                throw Error(fmt::format("point {} is not finite", k), file);
            for (float c : {p.x, p.y, p.z})
                detail::bounded(c, fmt::format("point {} coordinate {:g}", k, c), file);
            const float t = thickness ? load_le<float>(thickness + 4 * k) : 0;
            if (thickness && !(std::isfinite(t) && t >= 0))
                throw Error(fmt::format("the thickness {} of point {} is negative or not "
                                        "finite",
                                        t, k),
                            file);
            detail::bounded(t, fmt::format("the thickness {:g} of point {}", t, k), file);
            curves.points.push_back(p);
            curves.radii.push_back(thickness ? t / 2 : radius);
        }
        first += n;
    }
    if (dropped > 0)
        spdlog::warn("{}: dropped {} strands of a single point", file, dropped);
    if (curves.points.empty())
        throw Error("the file has no strand of 2 or more points", file);
    return curves;
}

}  // namespace loom::io
