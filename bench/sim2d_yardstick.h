#pragma once

// The yardstick of the sim2d benchmarks: a plain scalar double-precision uniform-grid
// tracer, written the obvious way (per-cell vectors of fiber indices, one circle at a
// time, std::sqrt), so that the optimised tracers are measured against it in the same
// run (bench/BENCHMARKS.md). The optics are trace_ray()'s at theta_i = 0.

#include <algorithm>
#include <cmath>
#include <vector>

#include <loom/core/rng.h>
#include <loom/math/fresnel.h>
#include <loom/sim2d/cross_section.h>

namespace loom::bench {

class YardstickTracer {
public:
    /// Cells about a fiber diameter wide.
    explicit YardstickTracer(const sim2d::CrossSection& cs)
        : m_fibers(cs.fibers), m_extent(cs.boundary_radius) {
        const double r = cs.fibers.empty() ? m_extent : cs.fibers.front().r;
        m_n = std::clamp(int(std::ceil(m_extent / r)), 1, 512);
        m_cell = 2 * m_extent / m_n;
        m_cells.resize(std::size_t(m_n) * std::size_t(m_n));
        for (std::size_t i = 0; i < m_fibers.size(); ++i) {
            const sim2d::Circle& f = m_fibers[i];
            const int x0 = cell_of(f.x - f.r), x1 = cell_of(f.x + f.r);
            const int y0 = cell_of(f.y - f.r), y1 = cell_of(f.y + f.r);
            for (int y = y0; y <= y1; ++y)
                for (int x = x0; x <= x1; ++x)
                    m_cells[std::size_t(y) * std::size_t(m_n) + std::size_t(x)].push_back(
                        int(i));
        }
    }

    /// One ray entering along +x at height y; returns its chords (-1: lost).
    int trace(double y, Rng& rng, double eta = 1.55) const {
        double ox = -2 * m_extent, oy = y, dx = 1, dy = 0;
        int exclude = -1, chords = 0;
        for (int events = 0; events < 1000; ++events) {
            const int hit = nearest(ox, oy, dx, dy, exclude);
            if (hit < 0) return chords;
            const sim2d::Circle& f = m_fibers[std::size_t(hit)];
            double t = entry(f, ox, oy, dx, dy);
            double px = ox + t * dx, py = oy + t * dy;
            double nx = (px - f.x) / f.r, ny = (py - f.y) / f.r;
            double cos_i = -(dx * nx + dy * ny);
            if (rng.uniform_double() < fresnel_dielectric(cos_i, eta)) {
                dx += 2 * cos_i * nx, dy += 2 * cos_i * ny;
            } else {
                refract(dx, dy, nx, ny, cos_i, 1 / eta);
                for (;; ++events) {
                    const double chord = -2 * f.r * (dx * nx + dy * ny);
                    px += chord * dx, py += chord * dy, ++chords;
                    nx = (px - f.x) / f.r, ny = (py - f.y) / f.r;
                    const double cos_in = dx * nx + dy * ny;
                    const double sin_out =
                        eta * std::sqrt(std::max(0.0, 1 - cos_in * cos_in));
                    if (events > 1000) return -1;
                    if (sin_out < 1
                        && rng.uniform_double() >= fresnel_dielectric(
                               std::sqrt(1 - sin_out * sin_out), eta)) {
                        refract(dx, dy, -nx, -ny, cos_in, eta);
                        break;
                    }
                    dx -= 2 * cos_in * nx, dy -= 2 * cos_in * ny;
                }
            }
            ox = px, oy = py, exclude = hit;
        }
        return -1;
    }

private:
    int cell_of(double v) const {
        return std::clamp(int((v + m_extent) / m_cell), 0, m_n - 1);
    }
    static double entry(const sim2d::Circle& f, double ox, double oy, double dx,
                        double dy) {
        const double qx = f.x - ox, qy = f.y - oy, qd = qx * dx + qy * dy;
        const double disc = qd * qd - (qx * qx + qy * qy - f.r * f.r);
        return disc < 0 || qd <= 0 ? -1 : qd - std::sqrt(disc);
    }
    static void refract(double& dx, double& dy, double nx, double ny, double cos_i,
                        double k) {
        const double cos_t = std::sqrt(std::max(0.0, 1 - k * k * (1 - cos_i * cos_i)));
        dx = k * dx + (k * cos_i - cos_t) * nx;
        dy = k * dy + (k * cos_i - cos_t) * ny;
    }
    /// The nearest fiber ahead, walking the cells along the ray (Amanatides & Woo).
    int nearest(double ox, double oy, double dx, double dy, int exclude) const {
        int ix = cell_of(ox), iy = cell_of(oy);
        const int sx = dx > 0 ? 1 : -1, sy = dy > 0 ? 1 : -1;
        const double inf = 1e300;
        double tx = dx != 0 ? ((ix + (dx > 0)) * m_cell - m_extent - ox) / dx : inf;
        double ty = dy != 0 ? ((iy + (dy > 0)) * m_cell - m_extent - oy) / dy : inf;
        const double dtx = dx != 0 ? m_cell / std::abs(dx) : inf;
        const double dty = dy != 0 ? m_cell / std::abs(dy) : inf;
        for (;;) {
            double best = inf;
            int hit = -1;
            for (int i : m_cells[std::size_t(iy) * std::size_t(m_n) + std::size_t(ix)]) {
                if (i == exclude) continue;
                const double t = entry(m_fibers[std::size_t(i)], ox, oy, dx, dy);
                if (t > 0 && t < best) best = t, hit = i;
            }
            if (hit >= 0 && best <= std::min(tx, ty)) return hit;
            if (tx < ty) {
                ix += sx, tx += dtx;
                if (ix < 0 || ix >= m_n) return hit;
            } else {
                iy += sy, ty += dty;
                if (iy < 0 || iy >= m_n) return hit;
            }
        }
    }

    std::vector<sim2d::Circle> m_fibers;
    double m_extent;
    int m_n = 1;
    double m_cell = 1;
    std::vector<std::vector<int>> m_cells;
};

}  // namespace loom::bench
