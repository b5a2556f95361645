// The lane tracer against the scalar one it replaces (trace_ray): the same distribution
// of exit directions, chords and path lengths on packings and at oblique incidence; a
// ray's result depends on its key alone; the AVX2 and the generic kernel agree to the
// bit.

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <loom/core/rng.h>
#include <loom/sim2d/circle_grid.h>
#include <loom/sim2d/lane_tracer.h>
#include <loom/sim2d/rough_tracer.h>
#include <loom/sim2d/tracer.h>

#include "support/statistics.h"

namespace loom::sim2d {
namespace {

/// What the two tracers' rays add up to: the exit directions of scattered rays in
/// `bins` azimuthal bins, fate counts, and the mean and spread of chords and length.
struct Summary {
    std::vector<double> hist;
    double unscattered = 0, lost = 0, chords = 0, chords2 = 0, length = 0, length2 = 0;
    double n = 0;

    explicit Summary(int bins) : hist(std::size_t(bins), 0.0) {}
    void add(const RayPath& p) {
        ++n;
        if (p.fate == RayFate::Unscattered) ++unscattered;
        if (p.fate == RayFate::Lost) ++lost;
        if (p.fate == RayFate::Scattered) {
            const double u = (std::atan2(double(p.dy), double(p.dx)) + std::numbers::pi)
                             / (2 * std::numbers::pi);
            hist[std::min(hist.size() - 1, std::size_t(u * double(hist.size())))] += 1;
        }
        chords += p.chords, chords2 += double(p.chords) * p.chords;
        length += p.length, length2 += double(p.length) * p.length;
    }
};

/// |mean_a - mean_b| in standard errors of the difference.
double z_score(double sum_a, double sum2_a, double sum_b, double sum2_b, double n) {
    const double ma = sum_a / n, mb = sum_b / n;
    const double va = sum2_a / n - ma * ma, vb = sum2_b / n - mb * mb;
    return std::abs(ma - mb) / std::sqrt((va + vb) / n);
}

/// Traces \p n rays stratified across the thread with the scalar tracer and the lane
/// tracer (or its generic kernel, whatever the CPU) and checks that their distributions
/// agree: a two-sample chi-square test of the exit directions (bins with fewer than 40
/// rays in both pooled) and z-scores of the means.
void expect_same_distribution(const CrossSection& cs, double theta_deg, int n,
                              bool generic = false) {
    const CircleGrid grid(cs);
    const LaneTracer lanes(grid);
    const Optics optics(1.55, theta_deg * std::numbers::pi / 180);
    const float R = grid.extent();
    constexpr int bins = 90;
    Summary scalar(bins), lane(bins);
    Rng rng(42, 0), keys(43, 0);
    std::vector<LaneRay> rays(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
        const float y = -R + 2 * R * float((i + 0.5) / n);
        scalar.add(trace_ray(grid, optics, y, rng, 1000));
        rays[std::size_t(i)] = {y, keys.next_u32(), keys.next_u32()};
    }
    std::vector<RayPath> out(rays.size());
    if (generic)
        lanes::trace_generic(lanes.scene(optics, 1000), rays.data(), rays.size(),
                             out.data());
    else
        lanes.trace(optics, rays.data(), rays.size(), out.data(), 1000);
    for (const RayPath& p : out) lane.add(p);

    double chi2 = 0, pooled_a = 0, pooled_b = 0;
    int dof = -1;
    for (int b = 0; b < bins; ++b) {
        pooled_a += scalar.hist[std::size_t(b)];
        pooled_b += lane.hist[std::size_t(b)];
        if (pooled_a + pooled_b < 40 && b + 1 < bins) continue;
        if (pooled_a + pooled_b == 0) break;
        chi2 += (pooled_a - pooled_b) * (pooled_a - pooled_b) / (pooled_a + pooled_b);
        ++dof;
        pooled_a = pooled_b = 0;
    }
    ASSERT_GT(dof, 10);
    const double p_value = test::gamma_q(0.5 * dof, 0.5 * chi2);
    EXPECT_GT(p_value, 1e-4) << "chi2 " << chi2 << " with " << dof << " dof";
    EXPECT_LT(z_score(scalar.chords, scalar.chords2, lane.chords, lane.chords2, n), 4.5);
    EXPECT_LT(z_score(scalar.length, scalar.length2, lane.length, lane.length2, n), 4.5);
    EXPECT_LT(std::abs(scalar.unscattered - lane.unscattered),
              4.5 * std::sqrt(scalar.unscattered + lane.unscattered) + 1);
    // A ray entering at grazing incidence meets the far wall at the critical angle,
    // where rounding may choose total internal reflection for good: rare, either way.
    EXPECT_LE(lane.lost, 1e-4 * n);
    EXPECT_LE(scalar.lost, 1e-4 * n);
}

/// Equal to the bit (the fields: RayPath has padding).
bool same(const RayPath& a, const RayPath& b) {
    auto bits = [](float x) { return std::bit_cast<std::uint32_t>(x); };
    return a.fate == b.fate && bits(a.dx) == bits(b.dx) && bits(a.dy) == bits(b.dy)
           && bits(a.length) == bits(b.length) && a.chords == b.chords;
}

CrossSection packing(double fiber_radius, std::uint64_t seed) {
    Rng rng(seed, 0);
    return random_packing({10, fiber_radius, 0.05, 20000}, rng);
}

}  // namespace

TEST(LaneTracer, MatchesTheScalarTracerOnPackings) {
    expect_same_distribution(packing(1, 5), 0, 200'000);
    expect_same_distribution(packing(0.5, 6), 0, 100'000);
    expect_same_distribution(packing(2, 7), 0, 200'000);
    expect_same_distribution(packing(0.3, 14), 0, 100'000);  // about 1100 fibers
}

TEST(LaneTracer, MatchesTheScalarTracerAtObliqueIncidence) {
    expect_same_distribution(packing(1, 8), 40, 200'000);
    expect_same_distribution(single_circle(10), 60, 200'000);
}

/// The rough 3D trace, lanes against trace_rough_ray: a two-sample chi-square test of
/// the exit directions in 18 theta x 36 phi bins (pooled as in the 2D test) and the means
/// of chords and lengths.
void expect_same_rough_distribution(const CrossSection& cs, double theta_deg,
                                    double alpha, int n, bool generic = false) {
    SCOPED_TRACE("theta_i " + std::to_string(theta_deg) + ", alpha "
                 + std::to_string(alpha));
    const CircleGrid grid(cs);
    const LaneTracer lanes(grid);
    const RoughOptics optics(1.55, theta_deg * std::numbers::pi / 180, alpha);
    const float R = grid.extent();
    constexpr int theta_bins = 18, phi_bins = 36;
    std::vector<double> ha(theta_bins * phi_bins), hb(ha.size());
    double ca = 0, ca2 = 0, cb = 0, cb2 = 0, la = 0, la2 = 0, lb = 0, lb2 = 0;
    auto bin = [&](const RoughRayPath& p) {
        const double u = (std::atan2(double(p.dy), double(p.dx)) + std::numbers::pi)
                         / (2 * std::numbers::pi);
        const double v =
            (std::asin(std::clamp(double(p.dz), -1.0, 1.0)) + std::numbers::pi / 2)
            / std::numbers::pi;
        return std::min(theta_bins - 1, int(v * theta_bins)) * phi_bins
               + std::min(phi_bins - 1, int(u * phi_bins));
    };
    Rng rng(42, 0), keys(43, 0);
    std::vector<LaneRay> rays(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
        const float y = -R + 2 * R * float((i + 0.5) / n);
        const RoughRayPath p = trace_rough_ray(grid, optics, y, rng, 1000);
        if (p.fate == RayFate::Scattered) ha[std::size_t(bin(p))] += 1;
        ca += p.chords, ca2 += double(p.chords) * p.chords;
        la += p.length, la2 += double(p.length) * p.length;
        rays[std::size_t(i)] = {y, keys.next_u32(), keys.next_u32()};
    }
    std::vector<RoughRayPath> out(rays.size());
    if (generic) {
        lanes::trace_rough_generic(lanes.scene(optics, 1000), rays.data(), rays.size(),
                                   out.data());
    } else {
        lanes.trace_rough(optics, rays.data(), rays.size(), out.data(), 1000);
    }
    for (const RoughRayPath& p : out) {
        if (p.fate == RayFate::Scattered) hb[std::size_t(bin(p))] += 1;
        cb += p.chords, cb2 += double(p.chords) * p.chords;
        lb += p.length, lb2 += double(p.length) * p.length;
    }
    double chi2 = 0, pa = 0, pb = 0;
    int dof = -1;
    for (std::size_t b = 0; b < ha.size(); ++b) {
        pa += ha[b], pb += hb[b];
        if (pa + pb < 40 && b + 1 < ha.size()) continue;
        if (pa + pb == 0) break;
        chi2 += (pa - pb) * (pa - pb) / (pa + pb);
        ++dof;
        pa = pb = 0;
    }
    ASSERT_GT(dof, 20);
    EXPECT_GT(test::gamma_q(0.5 * dof, 0.5 * chi2), 1e-4)
        << "chi2 " << chi2 << " with " << dof << " dof";
    EXPECT_LT(z_score(ca, ca2, cb, cb2, n), 4.5);
    EXPECT_LT(z_score(la, la2, lb, lb2, n), 4.5);
}

TEST(LaneTracer, RoughFibersMatchTheScalarRoughTracer) {
    expect_same_rough_distribution(packing(1, 13), 0, 0.1, 200'000);
    expect_same_rough_distribution(packing(1, 14), 30, 0.3, 200'000);
    expect_same_rough_distribution(single_circle(10), 45, 0.2, 200'000);
    // Smooth, in 3D: every ray leaves on the specular cone, theta_o = -25 degrees, in the
    // middle of a theta bin (not on an edge, where rounding would pick the bin).
    expect_same_rough_distribution(packing(2, 15), 25, 0, 200'000);
}

TEST(LaneTracer, TheGenericKernelsMatchTheScalarTracers) {
    expect_same_distribution(packing(1, 11), 0, 200'000, true);
    expect_same_distribution(packing(0.5, 12), 30, 100'000, true);
    expect_same_rough_distribution(packing(1, 16), 10, 0.1, 100'000, true);
}

// A ray's path is a function of its key: traced alone or among others, in any lane.
TEST(LaneTracer, ARaysResultDependsOnItsKeyAlone) {
    const CircleGrid grid(packing(1, 9));
    const LaneTracer lanes(grid);
    const Optics optics(1.55, 0.3);
    std::vector<LaneRay> rays;
    Rng keys(1, 0);
    for (int i = 0; i < 37; ++i)
        rays.push_back({-9.5f + 0.5f * float(i % 38), keys.next_u32(), keys.next_u32()});
    std::vector<RayPath> together(rays.size());
    lanes.trace(optics, rays.data(), rays.size(), together.data(), 1000);
    for (std::size_t i = 0; i < rays.size(); ++i) {
        RayPath alone;
        lanes.trace(optics, &rays[i], 1, &alone, 1000);
        EXPECT_TRUE(same(alone, together[i])) << i;
    }
}

// The AVX2 kernel (where the CPU has it) fuses products and sums, the generic one does
// not: the same paths up to rounding (a rounding now and then flips a Fresnel choice,
// and a path that differs once differs from then on), and each kernel the same bits
// every time.
TEST(LaneTracer, TheAvx2AndGenericKernelsTraceTheSamePaths) {
    if (!LaneTracer::uses_avx2()) GTEST_SKIP() << "this CPU has no AVX2 and FMA";
    const CircleGrid grid(packing(1, 10));
    const LaneTracer tracer(grid);  // owns the arrays the scene points into
    const lanes::Scene scene = tracer.scene(Optics(1.55, 0.5), 1000);
    std::vector<LaneRay> rays;
    Rng keys(2, 0);
    for (int i = 0; i < 5000; ++i)
        rays.push_back(
            {-10 + 20 * keys.uniform_float(), keys.next_u32(), keys.next_u32()});
    std::vector<RayPath> a(rays.size()), b(rays.size()), again(rays.size());
    lanes::trace_avx2(scene, rays.data(), rays.size(), a.data());
    lanes::trace_generic(scene, rays.data(), rays.size(), b.data());
    lanes::trace_avx2(scene, rays.data(), rays.size(), again.data());
    int same_path = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
        ASSERT_TRUE(same(a[i], again[i])) << i;
        same_path += a[i].fate == b[i].fate && a[i].chords == b[i].chords
                     && std::abs(a[i].dx - b[i].dx) < 1e-3f
                     && std::abs(a[i].dy - b[i].dy) < 1e-3f
                     && std::abs(a[i].length - b[i].length) < 1e-3f * (1 + b[i].length);
    }
    EXPECT_GT(same_path, 0.95 * double(rays.size()));  // 97.9 % when written
}

// What makes the lists exact: a fiber's list holds its nearest neighbours, and no fiber
// off it can be met within its reach of a point on it (centre distance minus both
// radii); each strip lists every fiber whose height range overlaps it, in order of
// leftmost point.
TEST(LaneTracer, TheFiberListsHoldEveryFiberWithinTheirReach) {
    const CircleGrid grid(packing(0.5, 30));
    const LaneTracer tracer(grid);
    const lanes::Fibers f = tracer.scene(Optics(1.55, 0), 1000).fibers;
    const std::vector<CircleGrid::Fiber>& fibers = grid.fibers();
    const int n = int(fibers.size());
    ASSERT_TRUE(f.lists);
    ASSERT_EQ(f.count, n);
    auto gap = [&](int i, int j) {
        return std::hypot(double(fibers[std::size_t(j)].x) - fibers[std::size_t(i)].x,
                          double(fibers[std::size_t(j)].y) - fibers[std::size_t(i)].y)
               - fibers[std::size_t(i)].r - fibers[std::size_t(j)].r;
    };
    int finite = 0;
    for (int i = 0; i < n; ++i) {
        std::vector<bool> listed(std::size_t(n), false);
        double farthest_listed = 0;
        for (int s = 0; s < lanes::neighbours; ++s) {
            const int j = f.neighbour_id[i * lanes::neighbours + s];
            ASSERT_TRUE(j >= 0 && j < n && j != i);
            listed[std::size_t(j)] = true;
            farthest_listed =
                std::max(farthest_listed, gap(i, j) + fibers[std::size_t(j)].r);
        }
        finite += std::isfinite(f.reach[i]);
        for (int j = 0; j < n; ++j) {
            if (j == i || listed[std::size_t(j)]) continue;
            EXPECT_GE(gap(i, j), double(f.reach[i])) << i << " " << j;
            EXPECT_GE(gap(i, j) + fibers[std::size_t(j)].r, farthest_listed - 1e-6);
        }
    }
    EXPECT_EQ(finite, n);  // 180 fibers: no list holds them all
    const double h = 1 / double(f.strip_inv_h);
    for (int k = 0; k < f.strips; ++k) {
        const double lo = f.strip_y0 + k * h, hi = lo + h;
        std::vector<int> members;
        float previous = -std::numeric_limits<float>::infinity();
        for (int b = f.strip_begin[k]; b < f.strip_begin[k + 1]; ++b) {
            EXPECT_GE(f.strip_front[b], previous);
            previous = f.strip_front[b];
            for (int l = 0; l < 8; ++l)
                if (f.strip_id[b * 8 + l] >= 0) members.push_back(f.strip_id[b * 8 + l]);
        }
        for (int j = 0; j < n; ++j) {
            const CircleGrid::Fiber& c = fibers[std::size_t(j)];
            if (c.y + c.r > lo + 1e-4 && c.y - c.r < hi - 1e-4) {
                EXPECT_NE(std::find(members.begin(), members.end(), j), members.end())
                    << "strip " << k << " misses fiber " << j;
            }
        }
    }
}

// The per-ray lists (a fiber's neighbours, a strip's fibers; LaneTracer::Query::Lists)
// must find the fiber that testing every fiber finds, or the paths would part: the same
// paths to the bit, in both kernels, in 2D and through rough fibers, on packings dense
// enough for wide gaps and exits to fall back (r = 0.3: about 1100 fibers, r = 0.5: 180)
// and on the sparser ones that still have lists (r = 1: 46 fibers).
TEST(LaneTracer, TheFiberListsFindWhatTestingEveryFiberFinds) {
    auto bits = [](float x) { return std::bit_cast<std::uint32_t>(x); };
    for (const double r : {0.3, 0.5, 1.0}) {
        const CircleGrid grid(packing(r, 20 + std::uint64_t(r * 10)));
        ASSERT_GT(grid.fibers().size(), lanes::all_lanes_fibers);
        const LaneTracer lists(grid, LaneTracer::Query::Lists);
        const LaneTracer all(grid, LaneTracer::Query::AllLanes);
        std::vector<LaneRay> rays;
        Rng keys(3, 0);
        for (int i = 0; i < 20000; ++i)
            rays.push_back(
                {-10 + 20 * keys.uniform_float(), keys.next_u32(), keys.next_u32()});
        const std::size_t n = rays.size();
        for (const double theta : {0.0, 0.6}) {
            const Optics optics(1.55, theta);
            std::vector<RayPath> a(n), b(n);
            lanes::trace_generic(lists.scene(optics, 1000), rays.data(), n, a.data());
            lanes::trace_generic(all.scene(optics, 1000), rays.data(), n, b.data());
            for (std::size_t i = 0; i < n; ++i)
                ASSERT_TRUE(same(a[i], b[i])) << r << " " << i;
            if (LaneTracer::uses_avx2()) {
                lanes::trace_avx2(lists.scene(optics, 1000), rays.data(), n, a.data());
                lanes::trace_avx2(all.scene(optics, 1000), rays.data(), n, b.data());
                for (std::size_t i = 0; i < n; ++i)
                    ASSERT_TRUE(same(a[i], b[i])) << r << " " << i;
            }
            const RoughOptics rough(1.55, theta, 0.2);
            std::vector<RoughRayPath> c(n), d(n);
            lists.trace_rough(rough, rays.data(), n, c.data(), 1000);
            all.trace_rough(rough, rays.data(), n, d.data(), 1000);
            for (std::size_t i = 0; i < n; ++i)
                ASSERT_TRUE(c[i].fate == d[i].fate && c[i].chords == d[i].chords
                            && bits(c[i].dx) == bits(d[i].dx)
                            && bits(c[i].dy) == bits(d[i].dy)
                            && bits(c[i].dz) == bits(d[i].dz)
                            && bits(c[i].length) == bits(d[i].length))
                    << r << " " << i;
        }
    }
}

}  // namespace loom::sim2d
