#include <charconv>
#include <cmath>
#include <memory>
#include <numbers>
#include <span>
#include <type_traits>

#include <fmt/format.h>
#include <oneapi/tbb/enumerable_thread_specific.h>

#include <loom/core/error.h>
#include <loom/core/parallel.h>
#include <loom/core/progress.h>
#include <loom/sim2d/angle_bins.h>
#include <loom/sim2d/circle_grid.h>
#include <loom/sim2d/lane_tracer.h>
#include <loom/sim2d/ray_tally.h>
#include <loom/sim2d/rough_tracer.h>
#include <loom/sim2d/simulation.h>
#include <loom/sim2d/tracer.h>

namespace loom::sim2d {

namespace {

constexpr long long k_rays_per_batch = 1 << 16;
/// Tallies are fixed point with this many fractional bits: integer sums are exact and
/// associative, so the thread-local tallies (and shards) add up to the same bits in any
/// order.
constexpr double k_fixed_scale = Sim2dTallies::fixed_scale;
constexpr int k_lobes = Sim2dTallies::lobes;

/// The shape of a setting's tallies.
struct TallyShape {
    std::size_t sigma = 0;
    int bins = 0;  ///< histogram bins (theta x phi for the 3D trace)
    bool lobes = false;

    explicit TallyShape(const Sim2dParams& p)
        : sigma(p.sigma_a.size()),
          bins(p.bins * std::max(1, p.theta_bins)),
          lobes(p.fibers == FiberSource::Single && p.theta_bins == 0) {}
    SettingTally zero() const {
        SettingTally t;
        t.hist.assign(sigma * std::size_t(bins), 0);
        t.lobe_hist.assign(lobes ? sigma * k_lobes * std::size_t(bins) : 0, 0);
        t.lost.assign(sigma, 0);
        return t;
    }
    bool fits(const SettingTally& t) const {
        return t.hist.size() == sigma * std::size_t(bins)
               && t.lobe_hist.size() == (lobes ? sigma * k_lobes * std::size_t(bins) : 0)
               && t.lost.size() == sigma;
    }
};

void add(SettingTally& to, const SettingTally& o) {
    for (std::size_t i = 0; i < to.hist.size(); ++i) to.hist[i] += o.hist[i];
    for (std::size_t i = 0; i < to.lobe_hist.size(); ++i)
        to.lobe_hist[i] += o.lobe_hist[i];
    for (std::size_t i = 0; i < to.lost.size(); ++i) to.lost[i] += o.lost[i];
    to.unscattered += o.unscattered;
    to.rays += o.rays;
}

/// A setting's work units: configuration major, then ray batch.
struct Units {
    long long batches = 0;
    std::uint64_t per_setting = 0;
    std::uint64_t begin = 0, end = 0;  ///< the shard's block

    Units(const Sim2dParams& p, const Shard& shard)
        : batches((p.rays + k_rays_per_batch - 1) / k_rays_per_batch),
          per_setting(std::uint64_t(p.effective_configs()) * std::uint64_t(batches)),
          begin(per_setting * std::uint64_t(shard.index - 1)
                / std::uint64_t(shard.count)),
          end(per_setting * std::uint64_t(shard.index) / std::uint64_t(shard.count)) {}
    /// Whether the shard traces any ray of configuration \p c.
    bool touches(std::uint64_t c) const {
        return c * std::uint64_t(batches) < end
               && (c + 1) * std::uint64_t(batches) > begin;
    }
};

/// One thread's sums of a setting's rays by row: [lobe (single circle) or theta bin (3D
/// trace)][azimuth bin], then a row of the lost rays.
struct RowSums {
    WeightSums sums;
    std::uint64_t rays = 0, unscattered = 0;

    RowSums(std::span<const double> sigma_a, const TallyShape& shape)
        : sums(sigma_a, (shape.lobes ? k_lobes : 1) * std::size_t(shape.bins) + 1) {}
    std::int32_t lost_row() const { return std::int32_t(sums.rows() - 1); }
};

/// Adds \p o's sums to \p to: the histogram is the sum over the lobes.
void add(SettingTally& to, const RowSums& o, const TallyShape& shape) {
    const std::size_t bins = std::size_t(shape.bins), lobes = shape.lobes ? k_lobes : 1;
    for (std::size_t s = 0; s < shape.sigma; ++s) {
        for (std::size_t l = 0; l < lobes; ++l)
            for (std::size_t b = 0; b < bins; ++b) {
                const std::uint64_t q = o.sums.at(l * bins + b, s);
                to.hist[s * bins + b] += q;
                if (shape.lobes) to.lobe_hist[(s * k_lobes + l) * bins + b] += q;
            }
        to.lost[s] += o.sums.at(std::size_t(o.lost_row()), s);
    }
    to.unscattered += o.unscattered;
    to.rays += o.rays;
}

/// How a setting's traced rays are tallied.
struct Tallying {
    int bins, theta_bins;  ///< theta_bins > 0: the 3D trace
    bool lobes, include_unscattered;
    float length_scale;  ///< the 3D length per unit path length of the tracer
    /// The centre of azimuth bin 0: what the bins pass sees of a ray tallied without a
    /// bin (lost, or unscattered and left out). An unscattered ray's own direction, +x,
    /// lies on a bin edge for even bin counts, where azimuth_bins asks atan2.
    float no_bin_dx, no_bin_dy;

    Tallying(const Sim2dParams& p, const TallyShape& shape, float length_scale_)
        : bins(p.bins),
          theta_bins(p.theta_bins),
          lobes(shape.lobes),
          include_unscattered(p.include_unscattered),
          length_scale(length_scale_),
          no_bin_dx(float(-std::cos(std::numbers::pi / p.bins))),
          no_bin_dy(float(-std::sin(std::numbers::pi / p.bins))) {}
    bool binned(RayFate fate) const {
        return fate == RayFate::Scattered
               || (fate == RayFate::Unscattered && include_unscattered);
    }
};

/// A chunk of traced rays as the tally reads them.
struct Chunk {
    static constexpr std::size_t size = 1024;
    float dx[size], dy[size], length[size];
    std::int32_t bin[size], row[size];
};

/// Tallies the \p m traced rays \p paths (RayPath or RoughRayPath; m <= Chunk::size)
/// into \p into: first the azimuth bins of all, in a pass of their own, then each ray's
/// row.
template <typename Path>
void tally(const Path* paths, std::size_t m, const Tallying& how, Chunk& chunk,
           RowSums& into) {
    for (std::size_t j = 0; j < m; ++j) {
        const bool binned = how.binned(paths[j].fate);
        chunk.dx[j] = binned ? paths[j].dx : how.no_bin_dx;
        chunk.dy[j] = binned ? paths[j].dy : how.no_bin_dy;
    }
    azimuth_bins(chunk.dx, chunk.dy, m, how.bins, chunk.bin);
    into.rays += m;
    for (std::size_t j = 0; j < m; ++j) {
        const Path& r = paths[j];
        std::int32_t row = chunk.bin[j];
        if constexpr (std::is_same_v<Path, RoughRayPath>)
            row += theta_bin(r.dz, how.theta_bins) * how.bins;
        else if (how.lobes)
            row += std::min(r.chords, k_lobes - 1) * how.bins;
        into.unscattered += r.fate == RayFate::Unscattered;
        chunk.row[j] = how.binned(r.fate)        ? row
                       : r.fate == RayFate::Lost ? into.lost_row()
                                                 : -1;  // unscattered, left out
        chunk.length[j] = r.length * how.length_scale;
    }
    into.sums.add(std::span(chunk.row, m), std::span(chunk.length, m));
}

/// The cross-sections of one setting and their grids.
struct Sections {
    std::vector<CrossSection> sections;
    std::vector<std::unique_ptr<CircleGrid>> grids;
    /// The lane tracer of each section it suits, else null.
    std::vector<std::unique_ptr<LaneTracer>> lanes;
};

/// The sections of the configurations \p units touches (the others stay empty); stops
/// early (leaving later sections empty) once \p stopped() is true.
template <typename Stopped>
Sections build_sections(const Sim2dParams& p, std::size_t radius_index,
                        const Units& units, const Stopped& stopped) {
    Sections s;
    const int n = p.effective_configs();
    s.sections.resize(std::size_t(n));
    s.grids.resize(std::size_t(n));
    s.lanes.resize(std::size_t(n));
    parallel_for(std::uint64_t(n), [&](std::uint64_t c) {
        if (stopped() || !units.touches(c)) return;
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
        if (LaneTracer::suits(*s.grids[c]))
            s.lanes[c] = std::make_unique<LaneTracer>(*s.grids[c]);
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

void Shard::validate() const {
    require(count >= 1 && count <= 1'000'000 && index >= 1 && index <= count,
            fmt::format("shard {}/{}: need 1 <= K <= N <= 1e6", index, count), "--shard");
}

Shard Shard::parse(std::string_view text) {
    Shard shard;
    const auto slash = text.find('/');
    const auto number = [](std::string_view t, int& v) {
        const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        return ec == std::errc() && end == t.data() + t.size();
    };
    require(slash != std::string_view::npos && number(text.substr(0, slash), shard.index)
                && number(text.substr(slash + 1), shard.count),
            fmt::format("shard '{}' is not K/N (e.g. 2/8)", text), "--shard");
    shard.validate();
    return shard;
}

Sim2dTallies trace_tallies(const Sim2dParams& p, const Shard& shard,
                           const std::atomic<bool>* stop) {
    p.validate();
    shard.validate();
    const bool rough = p.theta_bins > 0;
    const TallyShape shape(p);
    const std::size_t n_radii =
        p.fibers == FiberSource::Random ? p.fiber_radii.size() : 1;
    const Units units(p, shard);
    ProgressBar progress(rough ? "sim3d" : "sim2d",
                         (units.end - units.begin) * n_radii * p.theta_i_deg.size());
    auto stopped = [&] { return stop && stop->load(std::memory_order_relaxed); };

    Sim2dTallies out;
    out.shard = shard;
    for (std::size_t ri = 0; ri < n_radii && !stopped(); ++ri) {
        Sections sec = build_sections(p, ri, units, stopped);
        auto& stats = out.sections.emplace_back(sec.sections.size());
        for (std::size_t c = 0; c < sec.sections.size(); ++c)
            if (sec.grids[c])
                stats[c] = SectionStats{int(sec.sections[c].fibers.size()),
                                        sec.sections[c].packing_fraction()};
        for (std::size_t ti = 0; ti < p.theta_i_deg.size() && !stopped(); ++ti) {
            const double theta = p.theta_i_deg[ti] * std::numbers::pi / 180;
            const Optics optics(p.eta, theta);
            const RoughOptics rough_optics(p.eta, theta, p.roughness);
            const Tallying how(p, shape, rough ? 1.0f : optics.inv_cos_theta_t);
            const std::uint64_t setting = ri * p.theta_i_deg.size() + ti;
            tbb::enumerable_thread_specific<RowSums> sums(
                [&] { return RowSums(p.sigma_a, shape); });

            parallel_for(units.end - units.begin, [&](std::uint64_t k) {
                if (stopped()) return;
                const std::uint64_t unit = units.begin + k;
                const std::uint64_t config = unit / std::uint64_t(units.batches);
                const long long batch = (long long)(unit % std::uint64_t(units.batches));
                const CircleGrid& grid = *sec.grids[config];
                const LaneTracer* lanes = sec.lanes[config].get();
                const float R = grid.extent();
                Rng rng(p.seed, setting * units.per_setting + unit);
                RowSums& into = sums.local();
                // Batch b takes rays i = b, b + batches, ...: every batch spans the whole
                // diameter, stratified, so a partial run is still unbiased.
                auto height = [&](long long i, double u) {
                    return -R + 2 * R * float((double(i) + u) / double(p.rays));
                };
                // In chunks, tallied together. For the lane tracer each ray's height and
                // stream key come from the unit's stream (four numbers a ray, in ray
                // order, drawn at once), then all are traced together; the grid tracer
                // draws from that stream as it goes.
                LaneRay starts[Chunk::size];
                std::uint32_t draws[4 * Chunk::size];
                RayPath paths[Chunk::size];
                RoughRayPath rough_paths[Chunk::size];
                Chunk chunk;
                for (long long i = batch; i < p.rays;) {
                    const std::size_t m = std::size_t(std::min<long long>(
                        Chunk::size, (p.rays - i + units.batches - 1) / units.batches));
                    if (lanes) {
                        rng.fill(std::span(draws, 4 * m));
                        for (std::size_t j = 0; j < m; ++j, i += units.batches) {
                            const std::uint32_t* d = draws + 4 * j;
                            starts[j] = {height(i, Rng::to_double(d[0], d[1])), d[2],
                                         d[3]};
                        }
                        if (rough)
                            lanes->trace_rough(rough_optics, starts, m, rough_paths,
                                               p.max_interactions);
                        else
                            lanes->trace(optics, starts, m, paths, p.max_interactions);
                    } else {
                        for (std::size_t j = 0; j < m; ++j, i += units.batches) {
                            const float y = height(i, rng.uniform_double());
                            if (rough)
                                rough_paths[j] = trace_rough_ray(grid, rough_optics, y,
                                                                 rng, p.max_interactions);
                            else
                                paths[j] =
                                    trace_ray(grid, optics, y, rng, p.max_interactions);
                        }
                    }
                    if (rough)
                        tally(rough_paths, m, how, chunk, into);
                    else
                        tally(paths, m, how, chunk, into);
                }
                progress.advance();
            });

            SettingTally total = shape.zero();
            for (const RowSums& t : sums) add(total, t, shape);
            if (stopped()) out.complete = false;
            out.settings.push_back(std::move(total));
        }
    }
    if (stopped()) out.complete = false;
    progress.finish();
    return out;
}

Sim2dRun normalise(const Sim2dParams& p, const Sim2dTallies& tallies) {
    const bool rough = p.theta_bins > 0;
    const TallyShape shape(p);
    const int configs = p.effective_configs();
    const std::size_t n_theta = p.theta_i_deg.size();
    Sim2dRun run;
    run.complete = tallies.complete;
    for (std::size_t setting = 0; setting < tallies.settings.size(); ++setting) {
        const SettingTally& total = tallies.settings[setting];
        if (total.rays == 0) break;
        if (total.rays < std::uint64_t(configs) * std::uint64_t(p.rays))
            run.complete = false;
        const std::size_t ri = setting / n_theta, ti = setting % n_theta;
        double mean_fibers = 0, packing = 0;
        for (const std::optional<SectionStats>& st : tallies.sections[ri])
            if (st) {
                mean_fibers += double(st->fibers) / configs;
                packing += st->packing_fraction / configs;
            }

        const double n = double(total.rays);
        const double per_bin = 1
                               / (k_fixed_scale * n * (2 * std::numbers::pi / p.bins)
                                  * (rough ? std::numbers::pi / p.theta_bins : 1.0));
        for (std::size_t s = 0; s < shape.sigma; ++s) {
            Sim2dResult r;
            if (p.fibers == FiberSource::Random) r.fiber_radius = p.fiber_radii[ri];
            r.theta_i_deg = p.theta_i_deg[ti];
            r.sigma_a = p.sigma_a[s];
            r.intensity.resize(std::size_t(shape.bins));
            for (int b = 0; b < shape.bins; ++b) {
                std::uint64_t h =
                    total.hist[s * std::size_t(shape.bins) + std::size_t(b)];
                r.intensity[std::size_t(b)] = double(h) * per_bin;
                r.scattered += double(h) / k_fixed_scale / n;
            }
            if (shape.lobes) {
                r.lobes.emplace();
                for (int l = 0; l < k_lobes; ++l) {
                    auto& lobe = (*r.lobes)[std::size_t(l)];
                    lobe.resize(std::size_t(p.bins));
                    for (int b = 0; b < p.bins; ++b)
                        lobe[std::size_t(b)] =
                            double(total.lobe_hist[(s * k_lobes + std::size_t(l)) * p.bins
                                                   + std::size_t(b)])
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
    return run;
}

TallyMerger::TallyMerger(const Sim2dParams& params) : m_params(params) {}

void TallyMerger::add(const Sim2dTallies& part) {
    part.shard.validate();
    if (m_count == 0) {
        m_count = part.shard.count;
        m_seen.assign(std::size_t(m_count) + 1, false);
    }
    const int count = m_count;
    require(part.shard.count == count,
            fmt::format("shard {}/{} among parts of {} shards", part.shard.index,
                        part.shard.count, count),
            "merge");
    require(!m_seen[std::size_t(part.shard.index)],
            fmt::format("shard {}/{} is given twice", part.shard.index, count), "merge");
    m_seen[std::size_t(part.shard.index)] = true;
    require(part.complete,
            fmt::format("shard {}/{} did not finish (interrupted): run it again",
                        part.shard.index, count),
            "merge");

    const Sim2dParams& p = m_params;
    const TallyShape shape(p);
    const std::size_t n_radii =
        p.fibers == FiberSource::Random ? p.fiber_radii.size() : 1;
    const std::size_t n_settings = n_radii * p.theta_i_deg.size();
    const std::size_t configs = std::size_t(p.effective_configs());
    // The part's shapes first: what is allocated below is no larger than the part.
    const std::string at = fmt::format("shard {}/{}", part.shard.index, count);
    require(part.settings.size() == n_settings && part.sections.size() == n_radii,
            fmt::format("{}: {} settings, the parameters give {}", at,
                        part.settings.size(), n_settings),
            "merge");
    for (const SettingTally& t : part.settings)
        require(shape.fits(t),
                fmt::format("{}: tallies of another size than the parameters give", at),
                "merge");
    for (const auto& row : part.sections)
        require(row.size() == configs,
                fmt::format("{}: {} packings, the parameters give {}", at, row.size(),
                            configs),
                "merge");
    if (m_total.settings.empty()) {
        m_total.settings.assign(n_settings, shape.zero());
        m_total.sections.assign(n_radii,
                                std::vector<std::optional<SectionStats>>(configs));
    }
    for (std::size_t i = 0; i < n_settings; ++i)
        sim2d::add(m_total.settings[i], part.settings[i]);
    for (std::size_t ri = 0; ri < n_radii; ++ri)
        for (std::size_t c = 0; c < configs; ++c) {
            const auto& mine = part.sections[ri][c];
            auto& merged = m_total.sections[ri][c];
            if (!mine) continue;
            // Two parts that traced one packing built the same one.
            require(!merged
                        || (merged->fibers == mine->fibers
                            && merged->packing_fraction == mine->packing_fraction),
                    fmt::format("the parts disagree on packing {} of fiber radius {}",
                                c + 1, ri + 1),
                    "merge");
            merged = mine;
        }
}

Sim2dTallies TallyMerger::finish() {
    require(m_count > 0, "no parts to merge", "merge");
    for (int k = 1; k <= m_count; ++k)
        require(m_seen[std::size_t(k)], fmt::format("shard {}/{} is missing", k, m_count),
                "merge");
    for (std::size_t ri = 0; ri < m_total.sections.size(); ++ri)
        for (std::size_t c = 0; c < m_total.sections[ri].size(); ++c)
            require(
                m_total.sections[ri][c].has_value(),
                fmt::format("no part built packing {} of fiber radius {}", c + 1, ri + 1),
                "merge");
    const std::uint64_t expected =
        std::uint64_t(m_params.effective_configs()) * std::uint64_t(m_params.rays);
    for (const SettingTally& t : m_total.settings)
        require(t.rays == expected,
                fmt::format("the parts hold {} rays of a setting, the parameters give {}",
                            t.rays, expected),
                "merge");
    m_total.shard = {1, 1};
    m_total.complete = true;
    return std::move(m_total);
}

Sim2dTallies merge_tallies(const Sim2dParams& p, const std::vector<Sim2dTallies>& parts) {
    TallyMerger merger(p);
    for (const Sim2dTallies& part : parts) merger.add(part);
    return merger.finish();
}

Sim2dRun simulate(const Sim2dParams& p, const std::atomic<bool>* stop) {
    return normalise(p, trace_tallies(p, {1, 1}, stop));
}

}  // namespace loom::sim2d
