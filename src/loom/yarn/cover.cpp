#include <algorithm>
#include <cmath>
#include <vector>

#include <loom/core/error.h>
#include <loom/yarn/cover.h>

namespace loom::yarn {

double cover_factor(const Patch& patch, double per_mm) {
    const double ax = patch.lattice_a.x(), by = patch.lattice_b.y();
    require(ax > 0 && by > 0 && patch.lattice_a.y() == 0 && patch.lattice_b.x() == 0,
            "the cover factor needs an axis-aligned lattice", "weave");
    require(std::isfinite(per_mm) && per_mm >= 1 && per_mm <= 1e4,
            "the cover factor's grid must have 1 to 10000 points per mm", "weave");
    const long nx = std::max(1L, std::lround(ax * per_mm)),
               ny = std::max(1L, std::lround(by * per_mm));
    require(double(nx) * double(ny) <= 1e8, "the cover factor's grid is too large",
            "weave");
    std::vector<unsigned char> covered(std::size_t(nx * ny), 0);
    // A yarn along `along` (1: y, a warp end; 0: x, a pick) crosses grid line k of that
    // axis where a centerline segment spans it; the points of that line within the
    // half-width across are covered.
    for (const PatchYarn& yarn : patch.yarns) {
        const int along = yarn.warp ? 1 : 0, across = 1 - along;
        const long n_along = along ? ny : nx, n_across = along ? nx : ny;
        const double len_along = along ? by : ax, len_across = along ? ax : by;
        const double step_along = len_along / double(n_along),
                     step_across = len_across / double(n_across);
        const std::size_t n = yarn.points.size();
        for (std::size_t k = 0; k < n; ++k) {
            const Eigen::Vector3d& p = yarn.points[k];
            const Eigen::Vector3d q =
                k + 1 < n ? yarn.points[k + 1] : yarn.points[0] + yarn.period;
            const double lo = std::min(p[along], q[along]),
                         hi = std::max(p[along], q[along]);
            // Grid lines at (i + 1/2) step in [lo, hi).
            for (long i = long(std::ceil(lo / step_along - 0.5));
                 double(i) + 0.5 < hi / step_along; ++i) {
                const double at = (double(i) + 0.5) * step_along;
                const double t = hi > lo ? (at - p[along]) / (q[along] - p[along]) : 0;
                const double centre = p[across] + t * (q[across] - p[across]);
                const long line = ((i % n_along) + n_along) % n_along;
                const long first = long(
                               std::ceil((centre - yarn.half_width) / step_across - 0.5)),
                           last = long(std::floor((centre + yarn.half_width) / step_across
                                                  - 0.5));
                for (long j = first; j <= last && j - first < n_across; ++j) {
                    const long cell = ((j % n_across) + n_across) % n_across;
                    const long x = along ? cell : line, y = along ? line : cell;
                    covered[std::size_t(y * nx + x)] = 1;
                }
            }
        }
    }
    long count = 0;
    for (unsigned char c : covered) count += c;
    return double(count) / double(covered.size());
}

}  // namespace loom::yarn
