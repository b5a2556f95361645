#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <loom/sim2d/lane_tracer.h>

namespace loom::sim2d {
namespace {

constexpr int K = lanes::neighbours;

/// \p n rounded up to whole blocks of 8 fibers.
std::size_t padded(std::size_t n) {
    return (n + 7) / 8 * 8;
}

}  // namespace

LaneTracer::LaneTracer(const CircleGrid& grid, Query query)
    : m_start(-2 * grid.extent()) {
    const std::vector<CircleGrid::Fiber>& fibers = grid.fibers();
    float r_max = 0, bound = 0;
    for (const CircleGrid::Fiber& f : fibers) {
        m_x.push_back(f.x);
        m_y.push_back(f.y);
        m_r.push_back(f.r);
        m_r2.push_back(f.r * f.r);
        m_inv_r.push_back(1 / f.r);
        r_max = std::max(r_max, f.r);
        bound = std::max(bound, std::hypot(f.x, f.y) + f.r);
    }
    bound *= 1 + 1e-5f;
    m_bound2 = bound * bound;
    // Padding no ray hits: the square root of a negative number is NaN.
    const std::size_t n = fibers.size();
    m_x.resize(padded(n), 0), m_y.resize(padded(n), 0), m_r2.resize(padded(n), -1);
    if (query == Query::Lists && n > lanes::all_lanes_fibers) {
        build_neighbours(fibers, r_max);
        build_strips(fibers, bound);
    }
}

void LaneTracer::build_neighbours(const std::vector<CircleGrid::Fiber>& fibers,
                                  float r_max) {
    // Each fiber's K nearest neighbours by centre distance. A fiber j not listed for i
    // has |c_j - c_i| >= d, the distance of the nearest unlisted centre; a ray leaving
    // fiber i stays within r_i + t of c_i after distance t, so it cannot meet j before
    // t = d - r_i - r_j >= d - r_i - r_max (reduced a little for rounding).
    // After the fibers' lists, one of no fibers (index n).
    const std::size_t n = fibers.size();
    m_neighbour_xyr2.assign((n + 1) * 3 * K, 0);
    m_neighbour_id.assign((n + 1) * K, -1);
    for (int s = 0; s < K; ++s)
        m_neighbour_xyr2[n * 3 * K + s / 8 * 24 + 16 + s % 8] = -1;
    m_reach.assign(n, std::numeric_limits<float>::infinity());
    std::vector<std::size_t> order(n);
    std::vector<double> distance(n);
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = 0; j < n; ++j)
            distance[j] = j == i ? -1.0
                                 : std::hypot(double(fibers[j].x) - fibers[i].x,
                                              double(fibers[j].y) - fibers[i].y);
        std::iota(order.begin(), order.end(), 0);
        const std::size_t listed = std::min<std::size_t>(K, n - 1);
        // Fiber i itself sorts first (distance -1) and is skipped; after the listed
        // ones comes the nearest unlisted one.
        const std::size_t sorted = std::min(n, listed + 2);
        std::partial_sort(order.begin(), order.begin() + std::ptrdiff_t(sorted),
                          order.end(), [&](std::size_t a, std::size_t b) {
                              return distance[a] < distance[b]
                                     || (distance[a] == distance[b] && a < b);
                          });
        // Two blocks of 8: x, y, r2 each.
        float* xyr2 = &m_neighbour_xyr2[i * 3 * K];
        for (int s = 0; s < K; ++s) xyr2[s / 8 * 24 + 16 + s % 8] = -1;
        for (std::size_t s = 0; s < listed; ++s) {
            const std::size_t j = order[s + 1];
            float* slot = xyr2 + s / 8 * 24 + s % 8;
            slot[0] = fibers[j].x, slot[8] = fibers[j].y, slot[16] = m_r2[j];
            m_neighbour_id[i * K + s] = std::int32_t(j);
        }
        if (listed + 1 < n) {
            const double d = distance[order[listed + 1]];
            m_reach[i] = float((d - fibers[i].r - r_max) * (1 - 1e-4));
        }
    }
}

void LaneTracer::build_strips(const std::vector<CircleGrid::Fiber>& fibers, float bound) {
    // Strips about as high as a fiber is wide, each listing the fibers whose height
    // range overlaps it; the kernel finds a fiber's strips with the same arithmetic.
    float r_mean = 0;
    for (const CircleGrid::Fiber& f : fibers) r_mean += f.r;
    r_mean /= float(fibers.size());
    const int strips = std::clamp(int(bound / r_mean), 1, 1024);
    m_strip_y0 = -bound;
    m_strip_inv_h = float(strips) / (2 * bound);
    const auto strip_of = [&](float y) {
        return std::clamp(int((y - m_strip_y0) * m_strip_inv_h), 0, strips - 1);
    };
    std::vector<std::vector<std::int32_t>> members(static_cast<std::size_t>(strips));
    for (std::size_t j = 0; j < fibers.size(); ++j) {
        const CircleGrid::Fiber& f = fibers[j];
        for (int k = strip_of(f.y - f.r); k <= strip_of(f.y + f.r); ++k)
            members[std::size_t(k)].push_back(std::int32_t(j));
    }
    m_strip_begin.assign(1, 0);
    for (std::vector<std::int32_t>& list : members) {
        std::sort(list.begin(), list.end(), [&](std::int32_t a, std::int32_t b) {
            const float fa = fibers[std::size_t(a)].x - fibers[std::size_t(a)].r;
            const float fb = fibers[std::size_t(b)].x - fibers[std::size_t(b)].r;
            return fa < fb || (fa == fb && a < b);
        });
        // At least two blocks (what the kernel reads first), padded with no fibers.
        for (std::size_t s = 0; s < std::max<std::size_t>(list.size(), 16); s += 8) {
            const std::size_t block = m_strip_front.size();
            const float front = s < list.size() ? fibers[std::size_t(list[s])].x
                                                      - fibers[std::size_t(list[s])].r
                                                : std::numeric_limits<float>::infinity();
            m_strip_front.push_back(front);
            m_strip_xyr2.resize((block + 1) * 24, 0);
            m_strip_id.resize((block + 1) * 8, -1);
            float* xyr2 = &m_strip_xyr2[block * 24];
            for (int l = 0; l < 8; ++l) xyr2[16 + l] = -1;
            for (std::size_t l = 0; l < 8 && s + l < list.size(); ++l) {
                const std::size_t j = std::size_t(list[s + l]);
                xyr2[l] = fibers[j].x, xyr2[8 + l] = fibers[j].y, xyr2[16 + l] = m_r2[j];
                m_strip_id[block * 8 + l] = std::int32_t(j);
            }
        }
        m_strip_begin.push_back(std::int32_t(m_strip_front.size()));
    }
}

lanes::Fibers LaneTracer::fibers() const {
    return {m_x.data(),
            m_y.data(),
            m_r.data(),
            m_r2.data(),
            m_inv_r.data(),
            int(m_r.size()),
            int(m_x.size()),
            !m_reach.empty(),
            m_bound2,
            m_neighbour_xyr2.data(),
            m_neighbour_id.data(),
            m_reach.data(),
            m_strip_y0,
            m_strip_inv_h,
            m_strip_begin.empty() ? 0 : int(m_strip_begin.size()) - 1,
            m_strip_begin.data(),
            m_strip_xyr2.data(),
            m_strip_id.data(),
            m_strip_front.data()};
}

lanes::Scene LaneTracer::scene(const Optics& optics, int max_interactions) const {
    return {fibers(),     m_start,          optics.eta,
            optics.eta_p, optics.cos_theta, max_interactions};
}

lanes::RoughScene LaneTracer::scene(const RoughOptics& optics,
                                    int max_interactions) const {
    return {fibers(),         m_start,          optics.eta,      optics.alpha,
            optics.sin_theta, optics.cos_theta, max_interactions};
}

bool LaneTracer::uses_avx2() {
    static const bool avx2 =
        __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    return avx2;
}

void LaneTracer::trace(const Optics& optics, const LaneRay* rays, std::size_t n,
                       RayPath* out, int max_interactions) const {
    const lanes::Scene s = scene(optics, max_interactions);
    if (uses_avx2())
        lanes::trace_avx2(s, rays, n, out);
    else
        lanes::trace_generic(s, rays, n, out);
}

void LaneTracer::trace_rough(const RoughOptics& optics, const LaneRay* rays,
                             std::size_t n, RoughRayPath* out,
                             int max_interactions) const {
    const lanes::RoughScene s = scene(optics, max_interactions);
    if (uses_avx2())
        lanes::trace_rough_avx2(s, rays, n, out);
    else
        lanes::trace_rough_generic(s, rays, n, out);
}

}  // namespace loom::sim2d
