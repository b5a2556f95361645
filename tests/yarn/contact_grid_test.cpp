// The periodic grid of the contact search and the clearance check (yarn/contact_grid.h)
// against all-pairs loops written here: every near pair found exactly once, the
// clearance the same as over every pair of segments and nine periodic images, and the
// energy the same bytes at one and two threads.

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/core/parallel.h>
#include <loom/yarn/contact_grid.h>
#include <loom/yarn/relax.h>

namespace loom::yarn {
namespace {

using V3 = Eigen::Vector3d;

/// A twill patch with every node jittered (deterministically) by up to \p jitter, which
/// at 1 pushes some yarns into their neighbours.
Patch jittered_patch(int size, double flatness = 1, double jitter = 1) {
    PatchLayout layout;
    layout.ends = layout.picks = size;
    layout.nodes_per_crossing = 4;
    layout.flatness = flatness;
    Patch p = initial_patch(builtin_draft("twill:2/1"), layout);
    for (std::size_t y = 0; y < p.yarns.size(); ++y)
        for (std::size_t k = 0; k < p.yarns[y].points.size(); ++k)
            p.yarns[y].points[k] += jitter
                                    * V3(0.2 * std::sin(3.0 * double(k + 7 * y)),
                                         0.2 * std::cos(5.0 * double(k) + double(y)),
                                         0.1 * std::sin(1.0 + double(k * y)));
    return p;
}

/// The node pairs of different yarns within \p reach in the plane, by minimum image,
/// each as (smaller node, larger node) in (yarn, index) order.
std::map<std::pair<std::pair<int, int>, std::pair<int, int>>, int> near_by_all_pairs(
    const Patch& p, double reach) {
    std::map<std::pair<std::pair<int, int>, std::pair<int, int>>, int> out;
    const double lx = p.lattice_a.x(), ly = p.lattice_b.y();
    for (int a = 0; a < int(p.yarns.size()); ++a)
        for (int b = a + 1; b < int(p.yarns.size()); ++b)
            for (int i = 0; i < int(p.yarns[a].points.size()); ++i)
                for (int j = 0; j < int(p.yarns[b].points.size()); ++j) {
                    V3 d = p.yarns[b].points[j] - p.yarns[a].points[i];
                    d.x() -= lx * std::round(d.x() / lx);
                    d.y() -= ly * std::round(d.y() / ly);
                    if (std::hypot(d.x(), d.y()) < reach) out[{{a, i}, {b, j}}] = 0;
                }
    return out;
}

// Every pair within reach is visited, and no pair twice, whatever the number of cells:
// one or two cells a side (each distinct neighbour once) and many.
TEST(ContactGrid, VisitsEveryNearPairExactlyOnce) {
    const Patch p = jittered_patch(6);
    for (const double reach : {0.7, 1.5, 2.5, 4.0}) {
        auto want = near_by_all_pairs(p, reach);
        const ContactGrid grid(p, reach);
        std::map<std::pair<std::pair<int, int>, std::pair<int, int>>, int> seen;
        for (int row = 0; row < grid.rows(); ++row)
            grid.visit_row(row, [&](const NodeRef& a, const NodeRef& b) {
                ASSERT_NE(a.yarn, b.yarn);
                std::pair<int, int> x{a.yarn, a.index}, y{b.yarn, b.index};
                if (y < x) std::swap(x, y);
                ++seen[{x, y}];
            });
        for (const auto& [pair, count] : seen) EXPECT_EQ(count, 1) << "reach " << reach;
        for (const auto& [pair, zero] : want)
            EXPECT_EQ(seen.count(pair), 1u)
                << "reach " << reach << ": yarn " << pair.first.first << " node "
                << pair.first.second << " and yarn " << pair.second.first << " node "
                << pair.second.second << " not visited";
    }
    EXPECT_THROW(ContactGrid(p, 0), Error);
    EXPECT_THROW(ContactGrid(p, std::nan("")), Error);
}

/// The closest distance of two segments, searched over both parameters: a coarse grid,
/// then a fine one around its best point (the distance is convex in them).
double segment_distance(const V3& p0, const V3& p1, const V3& q0, const V3& q1) {
    const auto at = [&](double s, double t) {
        return ((p0 + (p1 - p0) * s) - (q0 + (q1 - q0) * t)).norm();
    };
    double best = std::numeric_limits<double>::infinity(), bs = 0, bt = 0;
    const int n = 20;
    for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j)
            if (const double d = at(double(i) / n, double(j) / n); d < best) {
                best = d;
                bs = double(i) / n;
                bt = double(j) / n;
            }
    const int m = 50;
    for (int i = -m; i <= m; ++i)
        for (int j = -m; j <= m; ++j) {
            const double s = std::clamp(bs + double(i) / (m * n), 0.0, 1.0);
            const double t = std::clamp(bt + double(j) / (m * n), 0.0, 1.0);
            best = std::min(best, at(s, t));
        }
    return best;
}

// min_clearance is the smallest distance, in the contact metric over the half-width sum
// (for crossing yarns each axis scaled by its own half-axis sum),
// between any two segments of different yarns, images in the eight neighbouring tiles
// included: round and flattened yarns.
TEST(ContactGrid, ClearanceIsTheMinimumOverAllSegmentsAndImages) {
    for (const double thinner : {1.0, 2.5})
        for (const double flatness : {1.0, 0.5}) {
            // The relaxed patch's yarns made 2.5 times thinner come no nearer than 1.5
            // of their half-width sums: min_clearance's second, wider search.
            Patch p = jittered_patch(3, flatness, thinner == 1 ? 1 : 0);
            if (thinner != 1) {
                ASSERT_TRUE(relax(p, RelaxParams{}).converged);
            }
            for (PatchYarn& y : p.yarns) {
                y.half_width /= thinner;
                y.half_height /= thinner;
            }
            double best = std::numeric_limits<double>::infinity();
            for (std::size_t a = 0; a < p.yarns.size(); ++a)
                for (std::size_t b = a + 1; b < p.yarns.size(); ++b) {
                    const PatchYarn &ya = p.yarns[a], &yb = p.yarns[b];
                    const double sum = ya.half_width + yb.half_width;
                    // The contact metric: for a warp and a weft, across each one its
                    // half-width plus the other's half-height.
                    const PatchYarn& warp = ya.warp ? ya : yb;
                    const PatchYarn& weft = ya.warp ? yb : ya;
                    const V3 m = ya.warp == yb.warp
                                     ? V3(1, 1, sum / (ya.half_height + yb.half_height))
                                     : V3(sum / (warp.half_width + weft.half_height),
                                          sum / (weft.half_width + warp.half_height),
                                          sum / (ya.half_height + yb.half_height));
                    auto at = [](const PatchYarn& y, std::size_t k) {
                        return k < y.points.size() ? y.points[k] : y.points[0] + y.period;
                    };
                    for (std::size_t i = 0; i < ya.points.size(); ++i)
                        for (std::size_t j = 0; j < yb.points.size(); ++j)
                            for (int tx = -1; tx <= 1; ++tx)
                                for (int ty = -1; ty <= 1; ++ty) {
                                    const V3 t = tx * p.lattice_a + ty * p.lattice_b;
                                    const V3 q0 = at(yb, j) + t, q1 = at(yb, j + 1) + t;
                                    if ((q0 - at(ya, i)).norm() > 3) continue;
                                    best = std::min(
                                        best, segment_distance(
                                                  m.cwiseProduct(at(ya, i)),
                                                  m.cwiseProduct(at(ya, i + 1)),
                                                  m.cwiseProduct(q0), m.cwiseProduct(q1))
                                                  / sum);
                                }
                }
            EXPECT_NEAR(min_clearance(p), best, 1e-3 * best) << "flatness " << flatness;
            if (thinner == 1)
                EXPECT_LT(best, 1) << "the jitter pushes yarns into each other";
            else
                EXPECT_GT(best, 1.5);
        }
}

// The energy and its gradient are sums in a fixed order: the same bytes at any thread
// count.
TEST(ContactGrid, EnergyIsTheSameAtOneAndTwoThreads) {
    const Patch p = jittered_patch(6);
    const auto rest = segment_lengths(p);
    const RelaxParams params;
    std::vector<double> g1, g2;
    set_thread_count(1);
    const double e1 = patch_energy(p, rest, params, &g1);
    set_thread_count(2);
    const double e2 = patch_energy(p, rest, params, &g2);
    set_thread_count(0);
    EXPECT_EQ(e1, e2);
    EXPECT_EQ(g1, g2);
    EXPECT_GT(e1, 0);
}

}  // namespace
}  // namespace loom::yarn
