#include <algorithm>
#include <cmath>

#include <loom/sim2d/circle_grid.h>

namespace loom::sim2d {

CircleGrid::CircleGrid(const CrossSection& section, double fibers_per_cell) {
    const double R = section.boundary_radius;
    const std::size_t n_fibers = section.fibers.size();
    m_n = std::clamp(int(std::lround(std::sqrt(double(n_fibers) / fibers_per_cell))), 1,
                     256);
    m_min = float(-R);
    m_cell = float(2 * R / m_n);
    m_inv_cell = 1 / m_cell;

    m_fibers.reserve(n_fibers);
    for (const Circle& c : section.fibers)
        m_fibers.push_back({float(c.x), float(c.y), float(c.r)});

    // Bin each fiber into every cell its bounding box overlaps.
    std::vector<std::vector<int>> cells(std::size_t(m_n) * std::size_t(m_n));
    auto cell_of = [&](double v) {
        return std::clamp(int((v + R) / m_cell), 0, m_n - 1);
    };
    for (std::size_t i = 0; i < n_fibers; ++i) {
        const Circle& c = section.fibers[i];
        for (int y = cell_of(c.y - c.r); y <= cell_of(c.y + c.r); ++y)
            for (int x = cell_of(c.x - c.r); x <= cell_of(c.x + c.r); ++x)
                cells[std::size_t(y) * m_n + x].push_back(int(i));
    }

    // Contiguous blocks per cell; empty slots get a circle of negative squared radius,
    // whose discriminant is always negative.
    m_cell_begin.assign(cells.size() + 1, 0);
    for (std::size_t c = 0; c < cells.size(); ++c) {
        m_cell_begin[c] = std::uint32_t(m_blocks.size());
        for (std::size_t k = 0; k < cells[c].size(); k += block_width) {
            Block b;
            for (int j = 0; j < block_width; ++j) {
                std::size_t slot = k + std::size_t(j);
                if (slot < cells[c].size()) {
                    const Fiber& f = m_fibers[std::size_t(cells[c][slot])];
                    b.cx[j] = f.x, b.cy[j] = f.y, b.r2[j] = f.r * f.r,
                    b.id[j] = cells[c][slot];
                } else {
                    b.cx[j] = b.cy[j] = 0, b.r2[j] = -1, b.id[j] = -1;
                }
            }
            m_blocks.push_back(b);
        }
    }
    m_cell_begin.back() = std::uint32_t(m_blocks.size());
}

double CircleGrid::block_fill() const {
    std::size_t filled = 0;
    for (const Block& b : m_blocks)
        for (int j = 0; j < block_width; ++j) filled += b.id[j] >= 0;
    return m_blocks.empty() ? 0 : double(filled) / double(m_blocks.size());
}

}  // namespace loom::sim2d
