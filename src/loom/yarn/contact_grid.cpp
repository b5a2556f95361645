#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/yarn/contact_grid.h>

namespace loom::yarn {

ContactGrid::ContactGrid(const Patch& patch, double reach) {
    require(std::isfinite(reach) && reach > 0,
            fmt::format("contact reach {} must be positive", reach), "relax");
    const double lx = patch.lattice_a.x(), ly = patch.lattice_b.y();
    // At most 4096 cells a side: a patch is at most 512 threads of a few cells each.
    m_nx = int(std::clamp(std::floor(lx / reach), 1.0, 4096.0));
    m_ny = int(std::clamp(std::floor(ly / reach), 1.0, 4096.0));
    m_cells.resize(std::size_t(m_nx) * std::size_t(m_ny));
    const auto wrapped = [](double x, double l, int n) {
        const double u = x / l - std::floor(x / l);
        return std::clamp(int(u * n), 0, n - 1);
    };
    for (int y = 0; y < int(patch.yarns.size()); ++y)
        for (int k = 0; k < int(patch.yarns[std::size_t(y)].points.size()); ++k) {
            const Eigen::Vector3d& q = patch.yarns[std::size_t(y)].points[std::size_t(k)];
            const int cx = wrapped(q.x(), lx, m_nx), cy = wrapped(q.y(), ly, m_ny);
            m_cells[std::size_t(cy) * std::size_t(m_nx) + std::size_t(cx)].push_back(
                {y, k});
        }
}

std::vector<int> ContactGrid::neighbours_after(int cx, int cy) const {
    std::vector<int> out;
    const int here = cy * m_nx + cx;
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
            const int ox = ((cx + dx) % m_nx + m_nx) % m_nx;
            const int oy = ((cy + dy) % m_ny + m_ny) % m_ny;
            const int id = oy * m_nx + ox;
            if (id >= here && std::find(out.begin(), out.end(), id) == out.end())
                out.push_back(id);
        }
    std::sort(out.begin(), out.end());
    return out;
}

}  // namespace loom::yarn
