#include <cmath>
#include <numeric>
#include <sstream>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/yarn/weave_draft.h>

namespace loom::yarn {

namespace {

constexpr const char* Where = "--pattern";

WeaveDraft blank(int ends, int picks, std::string name) {
    WeaveDraft d;
    d.ends = ends;
    d.picks = picks;
    d.name = std::move(name);
    d.warp_over.assign(std::size_t(ends) * picks, 0);
    d.warp_colors.assign(std::size_t(ends), RGB(1));
    d.weft_colors.assign(std::size_t(picks), RGB(1));
    d.warp_spacing.assign(std::size_t(ends), 1.0);
    d.weft_spacing.assign(std::size_t(picks), 1.0);
    d.warp_thickness.assign(std::size_t(ends), 0.5);
    d.weft_thickness.assign(std::size_t(picks), 0.5);
    return d;
}

template <typename Rule>
WeaveDraft make(int ends, int picks, const std::string& name, const Rule& rule) {
    WeaveDraft d = blank(ends, picks, name);
    for (int j = 0; j < picks; ++j)
        for (int i = 0; i < ends; ++i)
            d.warp_over[std::size_t(j) * ends + i] = rule(i, j);
    return d;
}

int parse_int(const std::string& text, const std::string& spec) {
    std::size_t used = 0;
    int v = 0;
    try {
        v = std::stoi(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used == 0 || used != text.size() || v < 1 || v > 1000)
        throw Error(fmt::format("'{}' in pattern '{}' is not a whole number in [1, 1000]",
                                text, spec),
                    Where);
    return v;
}

std::vector<std::string> split(const std::string& text, char sep) {
    std::vector<std::string> parts;
    std::stringstream in(text);
    for (std::string part; std::getline(in, part, sep);) parts.push_back(part);
    if (!text.empty() && text.back() == sep) parts.emplace_back();
    return parts;
}

/// The smallest p in [1, n] with equal(k, k + p) for every k < n - p.
template <typename Equal>
int period(int n, const Equal& equal) {
    for (int p = 1; p < n; ++p) {
        bool ok = true;
        for (int k = 0; k + p < n && ok; ++k) ok = equal(k, k + p);
        if (ok) return p;
    }
    return n;
}

}  // namespace

void WeaveDraft::validate() const {
    const std::string where = name.empty() ? "weave draft" : name;
    require(ends >= 1 && ends <= 10000 && picks >= 1 && picks <= 10000,
            fmt::format("{} ends x {} picks: each must be in [1, 10000]", ends, picks),
            where);
    require(warp_over.size() == std::size_t(ends) * picks
                && warp_colors.size() == std::size_t(ends)
                && weft_colors.size() == std::size_t(picks)
                && warp_spacing.size() == std::size_t(ends)
                && warp_thickness.size() == std::size_t(ends)
                && weft_spacing.size() == std::size_t(picks)
                && weft_thickness.size() == std::size_t(picks),
            "the per-thread lists do not match the thread counts", where);
    for (const auto* list :
         {&warp_spacing, &warp_thickness, &weft_spacing, &weft_thickness})
        for (double v : *list)
            require(
                std::isfinite(v) && v > 0 && v < 1e4,
                fmt::format("spacing or thickness {} mm must be positive and finite", v),
                where);
}

Repeat minimal_repeat(const WeaveDraft& d) {
    Repeat r;
    r.ends = period(d.ends, [&](int a, int b) {
        for (int j = 0; j < d.picks; ++j)
            if (d.over(a, j) != d.over(b, j)) return false;
        return true;
    });
    r.picks = period(d.picks, [&](int a, int b) {
        for (int i = 0; i < d.ends; ++i)
            if (d.over(i, a) != d.over(i, b)) return false;
        return true;
    });
    r.whole = d.ends % r.ends == 0 && d.picks % r.picks == 0;
    return r;
}

WeaveDraft builtin_draft(const std::string& spec) {
    std::vector<std::string> parts = split(spec, ':');
    const std::string& kind = parts.empty() ? spec : parts[0];
    if (kind == "plain" && parts.size() == 1)
        return make(2, 2, spec, [](int i, int j) { return (i + j) % 2 == 0; });
    if (kind == "basket" && parts.size() <= 2) {
        int n = parts.size() == 2 ? parse_int(parts[1], spec) : 2;
        return make(2 * n, 2 * n, spec,
                    [n](int i, int j) { return (i / n + j / n) % 2 == 0; });
    }
    if (kind == "twill" && (parts.size() == 2 || parts.size() == 3)) {
        std::vector<std::string> ud = split(parts[1], '/');
        if (ud.size() != 2)
            throw Error(
                fmt::format("twill needs UP/DOWN, e.g. twill:2/1 (got '{}')", spec),
                Where);
        int up = parse_int(ud[0], spec), down = parse_int(ud[1], spec), n = up + down;
        bool s_twill = false;
        if (parts.size() == 3) {
            if (parts[2] != "z" && parts[2] != "s")
                throw Error(
                    fmt::format("twill direction '{}' is neither z nor s", parts[2]),
                    Where);
            s_twill = parts[2] == "s";
        }
        // Z: the warp floats shift one end to the right per pick, so the diagonal rises
        // to the right; S mirrors it.
        return make(n, n, spec, [=](int i, int j) {
            int k = s_twill ? (i + j) % n : ((i - j) % n + n) % n;
            return k < up;
        });
    }
    if (kind == "satin" && (parts.size() == 2 || parts.size() == 3)) {
        int n = parse_int(parts[1], spec);
        if (n < 5)
            throw Error(fmt::format("satin needs at least 5 shafts (got {})", n), Where);
        int move = 0;
        if (parts.size() == 3) {
            move = parse_int(parts[2], spec);
        } else {
            move = n == 8 ? 3 : 2;
            while (std::gcd(move, n) != 1) ++move;
        }
        if (move < 2 || move > n - 2 || std::gcd(move, n) != 1)
            throw Error(
                fmt::format("satin move {} must be in [2, {}] and coprime with {}", move,
                            n - 2, n),
                Where);
        // Warp-faced: on pick j the weft binds over the single end (move * j) mod n.
        return make(n, n, spec, [=](int i, int j) { return i != (move * j) % n; });
    }
    throw Error(fmt::format("unknown pattern '{}' (plain, basket[:N], twill:U/D[:z|s], "
                            "satin:N[:MOVE], or a .wif file)",
                            spec),
                Where);
}

namespace {

double mean(const std::vector<double>& v) {
    double sum = 0;
    for (double x : v) sum += x;
    return sum / double(v.size());
}

}  // namespace

Density density(const WeaveDraft& d) {
    d.validate();
    return {10 / mean(d.warp_spacing), 10 / mean(d.weft_spacing)};
}

Density resolved(const Density& asked, const WeaveDraft& draft) {
    const Density own = density(draft);
    return {asked.ends > 0 ? asked.ends : own.ends,
            asked.picks > 0 ? asked.picks : own.picks};
}

void validate(const Density& d) {
    for (double per_cm : {d.ends, d.picks})
        require(std::isfinite(per_cm) && per_cm >= 0.1 && per_cm <= 1000,
                fmt::format("a density of {:g} threads per cm is outside [0.1, 1000]",
                            per_cm),
                "--density");
}

WeaveDraft at_density(const WeaveDraft& d, const Density& target) {
    validate(target);
    const Density now = density(d);
    WeaveDraft out = d;
    auto scale = [](std::vector<double>& v, double s) {
        for (double& x : v) x *= s;
    };
    scale(out.warp_spacing, now.ends / target.ends);
    scale(out.warp_thickness, now.ends / target.ends);
    scale(out.weft_spacing, now.picks / target.picks);
    scale(out.weft_thickness, now.picks / target.picks);
    return out;
}

WeaveDraft with_thickness(const WeaveDraft& d, double ratio) {
    require(std::isfinite(ratio) && ratio >= 0.05 && ratio <= 1.5,
            fmt::format("a thread thickness of {:g} x its spacing is outside [0.05, 1.5]",
                        ratio),
            "--thickness");
    WeaveDraft out = d;
    for (std::size_t i = 0; i < out.warp_thickness.size(); ++i)
        out.warp_thickness[i] = ratio * out.warp_spacing[i];
    for (std::size_t j = 0; j < out.weft_thickness.size(); ++j)
        out.weft_thickness[j] = ratio * out.weft_spacing[j];
    return out;
}

WeaveDraft crop(const WeaveDraft& d, const Repeat& r) {
    LOOM_DCHECK(r.ends <= d.ends && r.picks <= d.picks);
    WeaveDraft c = d;
    c.ends = r.ends;
    c.picks = r.picks;
    c.warp_over.resize(std::size_t(r.ends) * r.picks);
    for (int j = 0; j < r.picks; ++j)
        for (int i = 0; i < r.ends; ++i)
            c.warp_over[std::size_t(j) * r.ends + i] = d.over(i, j);
    c.warp_colors.resize(std::size_t(r.ends));
    c.warp_spacing.resize(std::size_t(r.ends));
    c.warp_thickness.resize(std::size_t(r.ends));
    c.weft_colors.resize(std::size_t(r.picks));
    c.weft_spacing.resize(std::size_t(r.picks));
    c.weft_thickness.resize(std::size_t(r.picks));
    return c;
}

std::string drawdown_text(const WeaveDraft& d) {
    std::string text;
    for (int j = d.picks - 1; j >= 0; --j) {
        for (int i = 0; i < d.ends; ++i) text += d.over(i, j) ? 'X' : '.';
        text += '\n';
    }
    return text;
}

}  // namespace loom::yarn
