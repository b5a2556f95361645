#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <map>
#include <optional>
#include <set>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/io/formats/text_scan.h>
#include <loom/io/formats/wif_file.h>

namespace loom::io {

namespace {

/// One key=value line of a section.
struct Entry {
    std::string key, value;
    int line;
};

/// A numbered data section ([THREADING], ...): thread index (0-based) -> entry.
using Numbered = std::map<int, const Entry*>;

std::string trim(const std::string& s) {
    std::size_t a = s.find_first_not_of(" \t\r\n"), b = s.find_last_not_of(" \t\r\n");
    return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

std::string upper(std::string s) {
    for (char& c : s) c = char(std::toupper(static_cast<unsigned char>(c)));
    return s;
}

class WifReader {
public:
    explicit WifReader(const std::filesystem::path& path) : m_file(path.string()) {
        const std::string bytes = detail::read_file(path);
        detail::Lines lines(bytes);
        std::string section;
        while (const std::optional<std::string_view> text = lines.next()) {
            const int line = lines.number();
            std::string t = trim(std::string(*text));
            if (t.empty() || t[0] == ';') continue;
            if (t.front() == '[') {
                if (t.back() != ']') fail(line, "a section header must end with ']'");
                section = upper(trim(t.substr(1, t.size() - 2)));
                m_sections[section];  // present, possibly empty
                m_section_line[section] = line;
                continue;
            }
            std::size_t eq = t.find('=');
            if (eq == std::string::npos)
                fail(line,
                     fmt::format("'{}' is neither [SECTION], key=value nor a ; comment",
                                 t));
            if (section.empty()) fail(line, "key=value before the first [SECTION]");
            std::string value = trim(t.substr(eq + 1));
            // A trailing " ; comment" on a value (after the closing quote of a quoted
            // one: Title="A ; B" keeps its text).
            std::size_t from = 0;
            if (!value.empty() && value.front() == '"')
                from = std::min(value.find('"', 1), value.size());
            if (std::size_t c = value.find(" ;", from); c != std::string::npos)
                value = trim(value.substr(0, c));
            m_sections[section].push_back({upper(trim(t.substr(0, eq))), value, line});
        }
    }

    [[noreturn]] void fail(int line, const std::string& what) const {
        detail::fail_at(m_file, line, what);
    }
    void warn(int line, const std::string& what) {
        m_warnings.push_back(line > 0 ? fmt::format("{}:{}: {}", m_file, line, what)
                                      : fmt::format("{}: {}", m_file, what));
    }

    bool has(const std::string& section) const { return m_sections.count(section) > 0; }
    /// The section is present and holds at least one key=value line.
    bool has_entries(const std::string& section) const {
        auto it = m_sections.find(section);
        return it != m_sections.end() && !it->second.empty();
    }
    int line_of(const std::string& section) const {
        auto it = m_section_line.find(section);
        return it == m_section_line.end() ? 0 : it->second;
    }

    const Entry* find(const std::string& section, const std::string& key) const {
        auto it = m_sections.find(section);
        if (it == m_sections.end()) return nullptr;
        const Entry* found = nullptr;
        for (const Entry& e : it->second)
            if (e.key == key) found = &e;  // the last one wins
        return found;
    }

    double number(const Entry& e) const {
        double v = 0;
        const char* end = e.value.data() + e.value.size();
        auto [ptr, ec] = std::from_chars(e.value.data(), end, v);
        if (ec != std::errc() || ptr != end || !std::isfinite(v))
            fail(e.line, fmt::format("{}={}: not a number", e.key, e.value));
        return v;
    }
    int integer(const Entry& e) const {
        double v = number(e);
        if (v != std::floor(v) || std::abs(v) > 1e7)
            fail(e.line, fmt::format("{}={}: not a whole number", e.key, e.value));
        return int(v);
    }
    std::vector<int> integers(const Entry& e) const {
        std::vector<int> out;
        std::size_t start = 0;
        while (start <= e.value.size()) {
            std::size_t comma = e.value.find(',', start);
            std::string item = trim(e.value.substr(
                start, comma == std::string::npos ? std::string::npos : comma - start));
            if (!item.empty()) out.push_back(integer(Entry{e.key, item, e.line}));
            if (comma == std::string::npos) break;
            start = comma + 1;
        }
        return out;
    }
    bool boolean(const Entry& e) const {
        std::string v = upper(e.value);
        if (v == "TRUE" || v == "ON" || v == "YES" || v == "1") return true;
        if (v == "FALSE" || v == "OFF" || v == "NO" || v == "0") return false;
        fail(e.line, fmt::format("{}={}: not a boolean (true/false, on/off, yes/no, 1/0)",
                                 e.key, e.value));
    }
    std::optional<int> optional_integer(const std::string& section,
                                        const std::string& key) const {
        const Entry* e = find(section, key);
        return e ? std::optional(integer(*e)) : std::nullopt;
    }

    /// A numbered section by thread index, 0-based; warns once if the file numbers from
    /// 0.
    Numbered numbered(const std::string& section) {
        Numbered out;
        auto it = m_sections.find(section);
        if (it == m_sections.end()) return out;
        bool zero_based = false;
        for (const Entry& e : it->second)
            if (integer_key(e) == 0) zero_based = true;
        if (zero_based)
            warn(line_of(section),
                 fmt::format("[{}] numbers from 0; read as 0-based", section));
        for (const Entry& e : it->second) {
            int k = integer_key(e) - (zero_based ? 0 : 1);
            if (k < 0)
                fail(e.line, fmt::format("index {} in [{}] is negative", e.key, section));
            if (k >= 100000)
                fail(e.line,
                     fmt::format("index {} in [{}] is too large", e.key, section));
            if (out.count(k))
                warn(e.line,
                     fmt::format("[{}] repeats {}; the last one wins", section, e.key));
            out[k] = &e;
        }
        return out;
    }

    std::vector<std::string> unknown_sections() const {
        static const std::set<std::string> known = {"WIF",
                                                    "CONTENTS",
                                                    "COLOR PALETTE",
                                                    "WARP SYMBOL PALETTE",
                                                    "WEFT SYMBOL PALETTE",
                                                    "TEXT",
                                                    "WEAVING",
                                                    "WARP",
                                                    "WEFT",
                                                    "NOTES",
                                                    "TIEUP",
                                                    "COLOR TABLE",
                                                    "WARP SYMBOL TABLE",
                                                    "WEFT SYMBOL TABLE",
                                                    "THREADING",
                                                    "WARP THICKNESS",
                                                    "WARP THICKNESS ZOOM",
                                                    "WARP SPACING",
                                                    "WARP SPACING ZOOM",
                                                    "WARP COLORS",
                                                    "WARP SYMBOLS",
                                                    "TREADLING",
                                                    "LIFTPLAN",
                                                    "WEFT THICKNESS",
                                                    "WEFT THICKNESS ZOOM",
                                                    "WEFT SPACING",
                                                    "WEFT SPACING ZOOM",
                                                    "WEFT COLORS",
                                                    "WEFT SYMBOLS",
                                                    "BITMAP IMAGE",
                                                    "BITMAP FILE",
                                                    "BITMAP IMAGE DATA"};
        std::vector<std::string> out;
        for (const auto& [name, entries] : m_sections)
            if (!known.count(name) && name.rfind("PRIVATE", 0) != 0) out.push_back(name);
        return out;
    }

    const std::string& file() const { return m_file; }
    std::vector<std::string>& warnings() { return m_warnings; }

private:
    int integer_key(const Entry& e) const {
        Entry k{e.key, e.key, e.line};
        double v = 0;
        const char* end = k.value.data() + k.value.size();
        auto [ptr, ec] = std::from_chars(k.value.data(), end, v);
        // Bounded, as integer() is, before the cast (fuzz_wif: a 67-digit key was UB).
        if (ec != std::errc() || ptr != end || v != std::floor(v) || std::abs(v) > 1e7)
            fail(e.line, fmt::format("'{}' is not a thread number", e.key));
        return int(v);
    }

    std::string m_file;
    std::map<std::string, std::vector<Entry>> m_sections;
    std::map<std::string, int> m_section_line;
    std::vector<std::string> m_warnings;
};

/// Millimetres per unit of a [WARP]/[WEFT] Units= value.
double millimetres_per(WifReader& r, const std::string& section) {
    const Entry* e = r.find(section, "UNITS");
    if (!e) return 25.4 / 720;  // the spec's default unit: decipoints
    std::string u = upper(e->value);
    if (u == "DECIPOINTS") return 25.4 / 720;
    if (u == "INCHES") return 25.4;
    if (u == "CENTIMETERS" || u == "CENTIMETRES") return 10;
    r.warn(e->line, fmt::format("unknown Units={}; read as decipoints", e->value));
    return 25.4 / 720;
}

double srgb_to_linear(double c) {
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

/// Per-thread colour, spacing and thickness of [WARP] or [WEFT] (\p side).
void thread_properties(WifReader& r, const std::string& side, int count,
                       const std::map<int, RGB>& table, std::vector<RGB>& colors,
                       std::vector<double>& spacing, std::vector<double>& thickness) {
    const double mm = millimetres_per(r, side);
    auto positive = [&](const Entry& e) {
        double v = r.number(e);
        if (!(v > 0))
            r.fail(e.line, fmt::format("{}={} must be positive", e.key, e.value));
        return v * mm;
    };
    const Entry* s = r.find(side, "SPACING");
    const Entry* t = r.find(side, "THICKNESS");
    spacing.assign(std::size_t(count), s ? positive(*s) : 1.0);
    thickness.assign(std::size_t(count), t ? positive(*t) : 0.8 * spacing.front());
    if (!s) r.warn(r.line_of(side), fmt::format("[{}] has no Spacing; using 1 mm", side));
    for (auto [k, e] : r.numbered(side + " SPACING"))
        if (k < count) spacing[std::size_t(k)] = positive(*e);
    for (auto [k, e] : r.numbered(side + " THICKNESS"))
        if (k < count) thickness[std::size_t(k)] = positive(*e);

    auto color = [&](const Entry& e) {
        int index = r.integer(e);
        auto it = table.find(index);
        if (it != table.end()) return it->second;
        r.warn(e.line,
               fmt::format("colour {} is not in [COLOR TABLE]; using white", index));
        return RGB(1);
    };
    const Entry* c = r.find(side, "COLOR");
    colors.assign(std::size_t(count), c ? color(*c) : RGB(1));
    for (auto [k, e] : r.numbered(side + " COLORS"))
        if (k < count) colors[std::size_t(k)] = color(*e);
}

/// [COLOR TABLE] as linear RGB, normalised by [COLOR PALETTE] Range.
std::map<int, RGB> color_table(WifReader& r) {
    double lo = 0, hi = 255;
    if (const Entry* e = r.find("COLOR PALETTE", "RANGE")) {
        std::vector<int> range = r.integers(*e);
        if (range.size() != 2 || range[1] <= range[0])
            r.fail(e->line,
                   fmt::format("Range={} must be min,max with max > min", e->value));
        lo = range[0];
        hi = range[1];
    }
    std::map<int, RGB> table;
    for (auto [k, e] : r.numbered("COLOR TABLE")) {
        std::vector<int> rgb = r.integers(*e);
        if (rgb.size() != 3)
            r.fail(e->line, fmt::format("colour {} needs r,g,b", e->key));
        RGB c;
        for (int i = 0; i < 3; ++i)
            c[i] = Float(srgb_to_linear(std::clamp((rgb[i] - lo) / (hi - lo), 0.0, 1.0)));
        table[r.integer(Entry{e->key, e->key, e->line})] = c;
    }
    return table;
}

}  // namespace

WifDocument read_wif_file(const std::filesystem::path& path) {
    WifReader r(path);
    if (!r.has("WIF")) throw Error("not a WIF file (no [WIF] section)", r.file());
    for (const std::string& name : r.unknown_sections())
        r.warn(r.line_of(name), fmt::format("ignoring the unknown section [{}]", name));

    // Threading: shafts per end; raised shafts per pick.
    Numbered threading = r.numbered("THREADING");
    if (threading.empty())
        throw Error("no [THREADING]: the file has no drawdown", r.file());
    // An empty section (some writers emit every section) is no data: an empty [LIFTPLAN]
    // must not replace a [TREADLING].
    const bool has_lift = r.has_entries("LIFTPLAN"),
               has_treadling = r.has_entries("TREADLING");
    if (!has_lift && !has_treadling)
        throw Error("no [TREADLING] or [LIFTPLAN]: the file has no drawdown", r.file());
    if (has_lift && has_treadling)
        r.warn(r.line_of("LIFTPLAN"),
               "both [LIFTPLAN] and [TREADLING]; using the lift plan");

    const std::optional<int> shafts_declared = r.optional_integer("WEAVING", "SHAFTS");
    const std::optional<int> treadles_declared =
        r.optional_integer("WEAVING", "TREADLES");
    bool rising = true;
    if (const Entry* e = r.find("WEAVING", "RISING SHED")) rising = r.boolean(*e);

    std::map<int, std::vector<int>> end_shafts, pick_raised;
    int max_shaft = 0;
    for (auto [k, e] : threading) {
        end_shafts[k] = r.integers(*e);
        for (int s : end_shafts[k]) max_shaft = std::max(max_shaft, s);
    }
    if (has_lift) {
        for (auto [k, e] : r.numbered("LIFTPLAN")) {
            pick_raised[k] = r.integers(*e);
            for (int s : pick_raised[k]) max_shaft = std::max(max_shaft, s);
        }
    } else {
        std::map<int, std::vector<int>> tieup;
        int max_treadle = 0;
        for (auto [k, e] : r.numbered("TIEUP")) {
            tieup[k] = r.integers(*e);
            max_treadle = std::max(max_treadle, k + 1);
            for (int s : tieup[k]) max_shaft = std::max(max_shaft, s);
        }
        if (treadles_declared && max_treadle > *treadles_declared)
            r.warn(r.line_of("TIEUP"),
                   fmt::format("[TIEUP] names {} treadles, [WEAVING] declares {}",
                               max_treadle, *treadles_declared));
        for (auto [k, e] : r.numbered("TREADLING")) {
            std::vector<int>& raised = pick_raised[k];
            for (int t : r.integers(*e)) {
                auto it = tieup.find(t - 1);
                if (it == tieup.end()) {
                    r.warn(e->line, fmt::format("treadle {} is not tied up", t));
                    continue;
                }
                raised.insert(raised.end(), it->second.begin(), it->second.end());
            }
        }
    }
    if (shafts_declared && max_shaft > *shafts_declared)
        r.warn(r.line_of("WEAVING"),
               fmt::format("shaft {} is used, [WEAVING] declares {}", max_shaft,
                           *shafts_declared));

    // Thread counts: [WARP]/[WEFT] Threads=, else (or if the data go further) the data.
    auto count = [&](const std::string& side, int from_data) {
        std::optional<int> declared = r.optional_integer(side, "THREADS");
        if (!declared) return from_data;
        if (*declared < 1)
            r.fail(r.find(side, "THREADS")->line, "Threads= must be at least 1");
        if (from_data > *declared)
            r.warn(r.find(side, "THREADS")->line,
                   fmt::format("[{}] Threads={} but the data name {}", side, *declared,
                               from_data));
        return std::max(*declared, from_data);
    };
    const int ends = count("WARP", threading.rbegin()->first + 1);
    const int picks =
        count("WEFT", pick_raised.empty() ? 1 : pick_raised.rbegin()->first + 1);
    if (ends > 10000 || picks > 10000)
        throw Error(fmt::format("{} ends x {} picks exceeds 10000 per side", ends, picks),
                    r.file());

    yarn::WeaveDraft d;
    d.ends = ends;
    d.picks = picks;
    d.name = path.stem().string();
    if (const Entry* e = r.find("TEXT", "TITLE"); e && !e->value.empty()) {
        d.name = e->value;
        if (d.name.size() >= 2 && d.name.front() == '"' && d.name.back() == '"')
            d.name = d.name.substr(1, d.name.size() - 2);
    }
    d.warp_over.assign(std::size_t(ends) * picks, 0);
    for (int j = 0; j < picks; ++j) {
        std::set<int> listed;
        if (auto it = pick_raised.find(j); it != pick_raised.end())
            listed.insert(it->second.begin(), it->second.end());
        for (int i = 0; i < ends; ++i) {
            auto it = end_shafts.find(i);
            if (it == end_shafts.end()) continue;  // unthreaded: never lifted
            bool raised = false;
            for (int s : it->second) {
                // Sinking shed: the listed shafts go down, the others up.
                bool up = listed.count(s) > 0;
                raised = raised || (rising ? up : !up);
            }
            d.warp_over[std::size_t(j) * ends + i] = raised;
        }
    }

    const std::map<int, RGB> table = color_table(r);
    thread_properties(r, "WARP", ends, table, d.warp_colors, d.warp_spacing,
                      d.warp_thickness);
    thread_properties(r, "WEFT", picks, table, d.weft_colors, d.weft_spacing,
                      d.weft_thickness);
    d.validate();
    return {std::move(d), std::move(r.warnings())};
}

}  // namespace loom::io
