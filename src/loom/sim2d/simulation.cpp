#include <cmath>
#include <memory>
#include <numbers>

#include <fmt/format.h>
#include <oneapi/tbb/enumerable_thread_specific.h>

#include <loom/core/error.h>
#include <loom/core/parallel.h>
#include <loom/core/progress.h>
#include <loom/sim2d/circle_grid.h>
#include <loom/sim2d/rough_tracer.h>
#include <loom/sim2d/simulation.h>
#include <loom/sim2d/tracer.h>

namespace loom::sim2d {

namespace {

constexpr long long k_rays_per_batch = 1 << 16;
/// Tallies are fixed point with this many fractional bits: integer sums are exact and
/// associative, so the thread-local tallies add up to the same bits in any order.
constexpr double k_fixed_scale = 268435456.0;  // 2^28
constexpr int k_lobes = 4;

/// One thread's tallies for one (fiber radius, theta_i) setting.
struct Tally {
    Tally(std::size_t n_sigma, int bins, bool lobes)
        : hist(n_sigma * std::size_t(bins)),
          lobe_hist(lobes ? n_sigma * k_lobes * std::size_t(bins) : 0),
          lost(n_sigma) {}
    std::vector<std::uint64_t> hist;       ///< [sigma][bin]
    std::vector<std::uint64_t> lobe_hist;  ///< [sigma][lobe][bin]
    std::vector<std::uint64_t> lost;       ///< [sigma]
    std::uint64_t unscattered = 0, rays = 0;

    void add(const Tally& o) {
        for (std::size_t i = 0; i < hist.size(); ++i) hist[i] += o.hist[i];
        for (std::size_t i = 0; i < lobe_hist.size(); ++i) lobe_hist[i] += o.lobe_hist[i];
        for (std::size_t i = 0; i < lost.size(); ++i) lost[i] += o.lost[i];
        unscattered += o.unscattered;
        rays += o.rays;
    }
};

std::uint64_t to_fixed(float w) {
    return std::uint64_t(double(w) * k_fixed_scale + 0.5);
}

int bin_of(float dx, float dy, int bins) {
    double u =
        (std::atan2(double(dy), double(dx)) + std::numbers::pi) / (2 * std::numbers::pi);
    return std::min(bins - 1, std::max(0, int(u * bins)));
}

/// The longitudinal bin of a unit direction whose component along the fibers is dz.
int theta_bin_of(float dz, int bins) {
    double u = (std::asin(std::clamp(double(dz), -1.0, 1.0)) + std::numbers::pi / 2)
               / std::numbers::pi;
    return std::min(bins - 1, std::max(0, int(u * bins)));
}

/// What the tally needs of a traced ray, from either tracer.
struct Traced {
    RayFate fate;
    int bin;       ///< histogram bin (theta-major for the 3D trace)
    float length;  ///< inside fibers, in 3D
    int chords;
};

/// The cross-sections of one setting and their grids.
struct Sections {
    std::vector<CrossSection> sections;
    std::vector<std::unique_ptr<CircleGrid>> grids;
};

/// Stops early (leaving later sections empty) once \p stopped() is true.
template <typename Stopped>
Sections build_sections(const Sim2dParams& p, std::size_t radius_index,
                        const Stopped& stopped) {
    Sections s;
    const int n = p.effective_configs();
    s.sections.resize(std::size_t(n));
    s.grids.resize(std::size_t(n));
    parallel_for(std::uint64_t(n), [&](std::uint64_t c) {
        if (stopped()) return;
        CrossSection cs;
        if (p.fibers == FiberSource::Single) {
            cs = single_circle(p.thread_radius);
        } else if (p.fibers == FiberSource::Given) {
            cs = p.given;
        } else {
            // Packing streams are keyed by (radius, config), apart from the ray streams.
            Rng rng(Rng::splitmix64(p.seed) ^ 0x5041434b494e47u,
                    (std::uint64_t(radius_index) << 32) | c);
            cs = random_packing(
                {p.thread_radius, p.fiber_radii[radius_index], p.gap, p.attempts}, rng);
        }
        s.grids[c] = std::make_unique<CircleGrid>(cs);
        s.sections[c] = std::move(cs);
    });
    return s;
}

}  // namespace

void Sim2dParams::validate() const {
    const std::string where = "sim2d";
    auto positive_finite = [](double x) { return std::isfinite(x) && x > 0; };
    if (fibers != FiberSource::Given)
        require(positive_finite(thread_radius),
                fmt::format("thread radius {} must be positive", thread_radius), where);
    if (fibers == FiberSource::Random) {
        require(!fiber_radii.empty(), "random fibers need at least one fiber radius",
                where);
        for (double r : fiber_radii) {
            require(positive_finite(r) && r < thread_radius,
                    fmt::format("fiber radius {} must be in (0, thread radius {})", r,
                                thread_radius),
                    where);
            check_fiber_count(thread_radius, r, where);
        }
        require(std::isfinite(gap) && gap >= 0 && gap < thread_radius,
                fmt::format("gap {} must be in [0, thread radius)", gap), where);
        require(attempts >= 1 && attempts <= 100'000'000,
                fmt::format("attempts {} must be in [1, 1e8]", attempts), where);
        require(configs >= 1 && configs <= 1'000'000,
                fmt::format("configs {} must be in [1, 1e6]", configs), where);
    }
    if (fibers == FiberSource::Given) sim2d::validate(given, where);
    require(rays >= 1 && rays <= 10'000'000'000ll,
            fmt::format("rays {} must be in [1, 1e10]", rays), where);
    require(double(effective_configs()) * double(rays) <= 1e10,
            fmt::format("configs x rays = {} exceeds 1e10",
                        double(effective_configs()) * double(rays)),
            where);
    require(std::isfinite(eta) && eta > 1 && eta <= 4,
            fmt::format("eta {} must be in (1, 4]", eta), where);
    require(!sigma_a.empty() && sigma_a.size() <= 64, "give 1 to 64 sigma_a values",
            where);
    for (double s : sigma_a)
        require(std::isfinite(s) && s >= 0 && s <= 1e6,
                fmt::format("sigma_a {} must be in [0, 1e6]", s), where);
    require(!theta_i_deg.empty() && theta_i_deg.size() <= 64,
            "give 1 to 64 theta_i values", where);
    for (double t : theta_i_deg)
        require(std::isfinite(t) && std::abs(t) < 90,
                fmt::format("theta_i {} degrees must be in (-90, 90)", t), where);
    require(bins >= 2 && bins <= 1'000'000,
            fmt::format("bins {} must be in [2, 1e6]", bins), where);
    require(max_interactions >= 1 && max_interactions <= 100'000'000,
            fmt::format("max interactions {} must be in [1, 1e8]", max_interactions),
            where);
    require(theta_bins >= 0 && theta_bins <= 100'000,
            fmt::format("theta bins {} must be in [1, 1e5]", theta_bins), where);
    require(double(bins) * std::max(1, theta_bins) * double(sigma_a.size()) <= 1e8,
            "bins x theta bins x sigma_a values exceeds 1e8", where);
    require(std::isfinite(roughness) && roughness >= 0 && roughness <= 1,
            fmt::format("roughness {} must be in [0, 1]", roughness), where);
    require(roughness == 0 || theta_bins > 0, "rough fibers need the 3D trace (sim3d)",
            where);
}

Sim2dRun simulate(const Sim2dParams& p, const std::atomic<bool>* stop) {
    p.validate();
    const bool rough = p.theta_bins > 0;
    const bool single = p.fibers == FiberSource::Single && !rough;  // lobes: 2D only
    const int hist_bins = p.bins * std::max(1, p.theta_bins);
    const std::size_t n_radii =
        p.fibers == FiberSource::Random ? p.fiber_radii.size() : 1;
    const std::size_t n_sigma = p.sigma_a.size();
    const int configs = p.effective_configs();
    const long long batches = (p.rays + k_rays_per_batch - 1) / k_rays_per_batch;
    const std::uint64_t units_per_setting =
        std::uint64_t(configs) * std::uint64_t(batches);
    ProgressBar progress(rough ? "sim3d" : "sim2d",
                         units_per_setting * n_radii * p.theta_i_deg.size());
    auto stopped = [&] { return stop && stop->load(std::memory_order_relaxed); };

    Sim2dRun run;
    for (std::size_t ri = 0; ri < n_radii && !stopped(); ++ri) {
        Sections sec = build_sections(p, ri, stopped);
        double mean_fibers = 0, packing = 0;
        for (const CrossSection& cs : sec.sections) {
            mean_fibers += double(cs.fibers.size()) / configs;
            packing += cs.packing_fraction() / configs;
        }
        for (std::size_t ti = 0; ti < p.theta_i_deg.size(); ++ti) {
            const double theta = p.theta_i_deg[ti] * std::numbers::pi / 180;
            const Optics optics(p.eta, theta);
            const RoughOptics rough_optics(p.eta, theta, p.roughness);
            auto trace = [&](const CircleGrid& grid, float y, Rng& rng) {
                if (!rough) {
                    RayPath r = trace_ray(grid, optics, y, rng, p.max_interactions);
                    return Traced{r.fate, bin_of(r.dx, r.dy, p.bins),
                                  r.length * optics.inv_cos_theta_t, r.chords};
                }
                RoughRayPath r =
                    trace_rough_ray(grid, rough_optics, y, rng, p.max_interactions);
                return Traced{r.fate,
                              theta_bin_of(r.dz, p.theta_bins) * p.bins
                                  + bin_of(r.dx, r.dy, p.bins),
                              r.length, r.chords};
            };
            const std::uint64_t setting = ri * p.theta_i_deg.size() + ti;
            tbb::enumerable_thread_specific<Tally> tallies(n_sigma, hist_bins, single);

            parallel_for(units_per_setting, [&](std::uint64_t unit) {
                if (stopped()) return;
                const std::uint64_t config = unit / std::uint64_t(batches);
                const long long batch = (long long)(unit % std::uint64_t(batches));
                const CircleGrid& grid = *sec.grids[config];
                const float R = grid.extent();
                Rng rng(p.seed, setting * units_per_setting + unit);
                Tally& tally = tallies.local();
                // Batch b takes rays k = b, b + batches, ...: every batch spans the whole
                // diameter, stratified, so a partial run is still unbiased.
                for (long long k = batch; k < p.rays; k += batches) {
                    float y = -R
                              + 2 * R
                                    * float((double(k) + rng.uniform_double())
                                            / double(p.rays));
                    Traced path = trace(grid, y, rng);
                    ++tally.rays;
                    if (path.fate == RayFate::Unscattered) {
                        ++tally.unscattered;
                        if (!p.include_unscattered) continue;
                    }
                    const int bin = path.bin;
                    int lobe = std::min(path.chords, k_lobes - 1);
                    for (std::size_t s = 0; s < n_sigma; ++s) {
                        float w = p.sigma_a[s] > 0
                                      ? std::exp(-float(p.sigma_a[s]) * path.length)
                                      : 1.0f;
                        std::uint64_t q = to_fixed(w);
                        if (path.fate == RayFate::Lost) {
                            tally.lost[s] += q;
                            continue;
                        }
                        tally.hist[s * hist_bins + bin] += q;
                        if (single)
                            tally.lobe_hist[(s * k_lobes + lobe) * p.bins + bin] += q;
                    }
                }
                progress.advance();
            });

            Tally total(n_sigma, hist_bins, single);
            for (const Tally& t : tallies) total.add(t);
            if (total.rays == 0) break;
            if (total.rays < std::uint64_t(configs) * std::uint64_t(p.rays))
                run.complete = false;

            const double n = double(total.rays);
            const double per_bin = 1
                                   / (k_fixed_scale * n * (2 * std::numbers::pi / p.bins)
                                      * (rough ? std::numbers::pi / p.theta_bins : 1.0));
            for (std::size_t s = 0; s < n_sigma; ++s) {
                Sim2dResult r;
                if (p.fibers == FiberSource::Random) r.fiber_radius = p.fiber_radii[ri];
                r.theta_i_deg = p.theta_i_deg[ti];
                r.sigma_a = p.sigma_a[s];
                r.intensity.resize(std::size_t(hist_bins));
                for (int b = 0; b < hist_bins; ++b) {
                    std::uint64_t h = total.hist[s * hist_bins + b];
                    r.intensity[b] = double(h) * per_bin;
                    r.scattered += double(h) / k_fixed_scale / n;
                }
                if (single) {
                    r.lobes.emplace();
                    for (int l = 0; l < k_lobes; ++l) {
                        auto& lobe = (*r.lobes)[std::size_t(l)];
                        lobe.resize(std::size_t(p.bins));
                        for (int b = 0; b < p.bins; ++b)
                            lobe[b] =
                                double(total.lobe_hist[(s * k_lobes + l) * p.bins + b])
                                * per_bin;
                    }
                }
                r.unscattered = double(total.unscattered) / n;
                r.lost = double(total.lost[s]) / k_fixed_scale / n;
                double unscattered_energy = p.include_unscattered ? 0 : r.unscattered;
                r.absorbed = std::max(0.0, 1 - r.scattered - unscattered_energy - r.lost);
                r.mean_fibers = mean_fibers;
                r.packing_fraction = packing;
                r.rays = (long long)total.rays;
                run.results.push_back(std::move(r));
            }
        }
    }
    if (stopped()) run.complete = false;
    progress.finish();
    return run;
}

}  // namespace loom::sim2d
