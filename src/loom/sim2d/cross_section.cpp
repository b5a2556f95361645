#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/sim2d/cross_section.h>

namespace loom::sim2d {

double CrossSection::packing_fraction() const {
    double area = 0;
    for (const Circle& c : fibers) area += c.r * c.r;
    return area / (boundary_radius * boundary_radius);
}

CrossSection single_circle(double radius) {
    require(std::isfinite(radius) && radius > 0,
            fmt::format("thread radius {} must be positive", radius), "single circle");
    return {radius, {{0, 0, radius}}};
}

namespace {

/// Uniform grid of cells of side >= 2r + d over [-R, R]^2 for the packing's overlap
/// test: a candidate can only conflict with fibers in its own and the 8 neighbouring
/// cells.
class PackingGrid {
public:
    PackingGrid(double extent, double cell) : m_extent(extent) {
        m_n = std::max(1, int(2 * extent / cell));
        m_cell = 2 * extent / m_n;
        m_cells.resize(std::size_t(m_n) * std::size_t(m_n));
    }
    int index(double v) const {
        return std::clamp(int((v + m_extent) / m_cell), 0, m_n - 1);
    }

    template <typename F>
    bool any_neighbour(double x, double y, const F& conflicts) const {
        int ix = index(x), iy = index(y);
        for (int j = std::max(0, iy - 1); j <= std::min(m_n - 1, iy + 1); ++j)
            for (int i = std::max(0, ix - 1); i <= std::min(m_n - 1, ix + 1); ++i)
                for (int k : m_cells[std::size_t(j) * m_n + i])
                    if (conflicts(k)) return true;
        return false;
    }
    void insert(double x, double y, int id) {
        m_cells[std::size_t(index(y)) * m_n + index(x)].push_back(id);
    }

private:
    double m_extent, m_cell;
    int m_n;
    std::vector<std::vector<int>> m_cells;
};

}  // namespace

void check_fiber_count(double thread_radius, double fiber_radius,
                       const std::string& where) {
    const double ratio = thread_radius / fiber_radius;
    require(ratio * ratio <= double(k_max_fibers),
            fmt::format("thread radius {:g} / fiber radius {:g}: up to {:.3g} fibers "
                        "would fit, more than the {:g} supported (R / r at most {:g})",
                        thread_radius, fiber_radius, ratio * ratio, double(k_max_fibers),
                        std::sqrt(double(k_max_fibers))),
            where);
}

CrossSection random_packing(const PackingParams& p, Rng& rng) {
    const std::string where = "random packing";
    require(std::isfinite(p.thread_radius) && p.thread_radius > 0,
            fmt::format("thread radius {} must be positive", p.thread_radius), where);
    require(std::isfinite(p.fiber_radius) && p.fiber_radius > 0
                && p.fiber_radius <= p.thread_radius,
            fmt::format("fiber radius {} must be in (0, thread radius {}]",
                        p.fiber_radius, p.thread_radius),
            where);
    require(std::isfinite(p.gap) && p.gap >= 0 && p.gap < p.thread_radius,
            fmt::format("gap {} must be in [0, thread radius)", p.gap), where);
    require(p.attempts >= 1 && p.attempts <= 100'000'000,
            fmt::format("attempts {} must be in [1, 1e8]", p.attempts), where);
    check_fiber_count(p.thread_radius, p.fiber_radius, where);

    const double r = p.fiber_radius, reach = p.thread_radius - r;
    const double min_dist2 = (2 * r + p.gap) * (2 * r + p.gap);
    CrossSection section{p.thread_radius, {}};
    PackingGrid grid(p.thread_radius, 2 * r + p.gap);
    for (int attempt = 0; attempt < p.attempts; ++attempt) {
        // Uniform in the disc of radius R - r.
        double rho = reach * std::sqrt(rng.uniform_double());
        double phi = 2 * std::numbers::pi * rng.uniform_double();
        double x = rho * std::cos(phi), y = rho * std::sin(phi);
        bool blocked = grid.any_neighbour(x, y, [&](int k) {
            const Circle& c = section.fibers[std::size_t(k)];
            return (c.x - x) * (c.x - x) + (c.y - y) * (c.y - y) < min_dist2;
        });
        if (blocked) continue;
        grid.insert(x, y, int(section.fibers.size()));
        section.fibers.push_back({x, y, r});
    }
    return section;
}

void validate(const CrossSection& s, const std::string& where) {
    require(std::isfinite(s.boundary_radius) && s.boundary_radius > 0,
            fmt::format("boundary radius {} must be positive", s.boundary_radius), where);
    require(!s.fibers.empty(), "the cross-section has no fibers", where);
    require(s.fibers.size() <= k_max_fibers,
            fmt::format("{} fibers is more than the {:g} supported", s.fibers.size(),
                        double(k_max_fibers)),
            where);
    const double R = s.boundary_radius;
    for (std::size_t i = 0; i < s.fibers.size(); ++i) {
        const Circle& c = s.fibers[i];
        auto fiber = [&] {
            return fmt::format("fiber {} ({} {} {})", i + 1, c.x, c.y, c.r);
        };
        require(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.r) && c.r > 0,
                fiber() + ": needs finite x, y and a positive radius", where);
        require(std::hypot(c.x, c.y) + c.r <= R * (1 + 1e-9),
                fmt::format("{} is not inside the boundary of radius {}", fiber(), R),
                where);
    }
    // Overlaps, by sweeping circles sorted by their left edge.
    std::vector<std::size_t> order(s.fibers.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return s.fibers[a].x - s.fibers[a].r < s.fibers[b].x - s.fibers[b].r;
    });
    for (std::size_t a = 0; a < order.size(); ++a) {
        const Circle& ca = s.fibers[order[a]];
        for (std::size_t b = a + 1; b < order.size(); ++b) {
            const Circle& cb = s.fibers[order[b]];
            if (cb.x - cb.r > ca.x + ca.r) break;
            double d = std::hypot(ca.x - cb.x, ca.y - cb.y);
            require(
                d >= ca.r + cb.r,
                fmt::format("fibers {} and {} overlap", std::min(order[a], order[b]) + 1,
                            std::max(order[a], order[b]) + 1),
                where);
        }
    }
}

}  // namespace loom::sim2d
