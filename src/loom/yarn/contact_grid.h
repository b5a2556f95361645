#pragma once

#include <cstddef>
#include <vector>

#include <loom/yarn/patch.h>

namespace loom::yarn {

/// Node \p index of a yarn, as the contact search names it.
struct NodeRef {
    int yarn;
    int index;
};

/// \brief The nodes of a periodic patch binned in a grid over its lattice, wrapped at
/// its edges, with cells at least \p reach wide: every pair of nodes of different yarns
/// whose minimum-image distance in the cloth plane is below \p reach lies in one cell or
/// in two neighbouring ones. The contact search and the clearance check visit those
/// pairs, a row of cells at a time (rows are independent units for parallel_for), so
/// that their cost grows with the number of nodes, not with its square.
class ContactGrid {
public:
    /// Throws Error unless \p reach is positive and finite.
    ContactGrid(const Patch& patch, double reach);

    int rows() const { return m_ny; }

    /// Calls \p visit(a, b) once for every pair of nodes of different yarns whose cells
    /// are the same or neighbours and whose first cell lies in row \p row, in a fixed
    /// order. Over all rows every such pair is visited exactly once; with fewer than
    /// three cells in a direction, each distinct neighbouring cell counts once.
    template <typename Visit>
    void visit_row(int row, const Visit& visit) const {
        for (int cx = 0; cx < m_nx; ++cx) {
            const int here = row * m_nx + cx;
            const std::vector<int> neighbours = neighbours_after(cx, row);
            for (const int there : neighbours) {
                const std::vector<NodeRef>& a = m_cells[std::size_t(here)];
                const std::vector<NodeRef>& b = m_cells[std::size_t(there)];
                for (std::size_t i = 0; i < a.size(); ++i)
                    for (std::size_t j = (there == here ? i + 1 : 0); j < b.size(); ++j)
                        if (a[i].yarn != b[j].yarn) visit(a[i], b[j]);
            }
        }
    }

private:
    /// The distinct cells among (cx, cy) and its eight wrapped neighbours whose index is
    /// not below its own, in increasing order.
    std::vector<int> neighbours_after(int cx, int cy) const;

    int m_nx = 1, m_ny = 1;
    std::vector<std::vector<NodeRef>> m_cells;  ///< row-major, nodes in patch order
};

}  // namespace loom::yarn
