#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <loom/sim2d/cross_section.h>
#include <loom/sim2d/ray_tally.h>

namespace loom::sim2d {

/// Which cross-sections are traced.
enum class FiberSource {
    Single,  ///< one circle of radius R: the single-fiber reference
    Random,  ///< random packings, one set per fiber radius, `configs` packings each
    Given,   ///< one given cross-section (e.g. read from a circles file)
};

/// \brief Everything a sim2d run depends on (DESIGN.md, sim2d geometry and units).
struct Sim2dParams {
    FiberSource fibers = FiberSource::Single;
    CrossSection given;               ///< the cross-section for FiberSource::Given
    double thread_radius = 10;        ///< R (Single, Random)
    std::vector<double> fiber_radii;  ///< r per setting (Random)
    double gap = 0.05;                ///< d (Random)
    int attempts = 20000;             ///< M (Random)
    int configs = 500;                ///< packings per fiber radius (Random; else 1)
    long long rays = 1'000'000;       ///< rays per configuration
    double eta = 1.55;
    std::vector<double> sigma_a = {0};  ///< absorption per unit length, all in one trace
    std::vector<double> theta_i_deg = {0};  ///< longitudinal incidence angles
    int bins = 360;
    std::uint64_t seed = 0;
    bool include_unscattered = false;  ///< put unscattered rays into the phi = 0 bin
    int max_interactions = 1000;       ///< interface events before a ray counts as lost
    /// > 0: the 3D trace through rough fibers (`loom sim3d`, trace_rough_ray), tallied in
    /// theta_bins longitudinal bins over [-90, 90] degrees as well as in phi.
    int theta_bins = 0;
    double roughness = 0;  ///< GGX alpha of the fiber surfaces (3D trace only)

    /// Throws Error naming the first parameter out of range.
    void validate() const;
    /// Packings traced per fiber radius: `configs` for Random, 1 otherwise.
    int effective_configs() const { return fibers == FiberSource::Random ? configs : 1; }
};

/// The distribution for one (fiber radius, theta_i, sigma_a).
struct Sim2dResult {
    std::optional<double>
        fiber_radius;  ///< nullopt for the single circle / given section
    double theta_i_deg = 0;
    double sigma_a = 0;
    /// Energy per radian per incident ray; bin k covers [-pi + k 2pi/N, -pi + (k+1)
    /// 2pi/N). For the 3D trace, energy per radian of phi and of theta_o per incident ray
    /// in bins [theta bin][phi bin] (row-major), theta bin j covering [-pi/2 + j pi/M,
    /// -pi/2 + (j+1) pi/M): summed over theta times pi/M it is the 2D distribution.
    std::vector<double> intensity;
    /// Single circle only: R, TT, TRT and higher orders, by internal chords.
    std::optional<std::array<std::vector<double>, 4>> lobes;
    double scattered = 0;    ///< fraction of energy in the histogram
    double unscattered = 0;  ///< fraction of rays that hit no fiber
    double absorbed = 0;     ///< fraction of energy absorbed
    double lost = 0;         ///< fraction of energy stopped by the interaction cap
    double mean_fibers = 0;  ///< fibers per cross-section, averaged over configurations
    double packing_fraction = 0;
    long long rays = 0;  ///< rays traced for this result
};

struct Sim2dRun {
    std::vector<Sim2dResult> results;
    bool complete = true;  ///< false if stopped early; results then hold what finished
};

/// \brief Part K of N of a run (K from 1): of each setting's work units (configuration
/// major, then ray batch: simulate()'s units), the contiguous block [(K - 1) U / N,
/// K U / N), so that a shard builds about 1/N of the packings.
struct Shard {
    int index = 1, count = 1;
    /// Throws Error unless 1 <= index <= count <= 1e6.
    void validate() const;
    /// The shard "K/N"; throws Error for any other text or an invalid shard.
    static Shard parse(std::string_view text);
};

/// The exact integer tallies of one (fiber radius, theta_i) setting: fixed point with
/// Sim2dTallies::fixed_scale to the unit, so that parts add up to the same bits.
struct SettingTally {
    std::vector<std::uint64_t> hist;       ///< [sigma][bin]
    std::vector<std::uint64_t> lobe_hist;  ///< [sigma][lobe][bin]: single circle only
    std::vector<std::uint64_t> lost;       ///< [sigma]
    std::uint64_t unscattered = 0, rays = 0;
};

/// What a packing contributes to its results besides its rays.
struct SectionStats {
    int fibers = 0;
    double packing_fraction = 0;
};

/// \brief A run's (or a shard's) tallies before normalisation: what `loom sim2d
/// --shard` writes and `loom merge` adds up.
struct Sim2dTallies {
    static constexpr double fixed_scale = WeightSums::fixed_scale;  ///< 2^28
    static constexpr int lobes = 4;  ///< R, TT, TRT, higher
    Shard shard;
    /// One per (fiber radius, theta_i), radius major, for the settings reached.
    std::vector<SettingTally> settings;
    /// [radius][configuration]: the packings this part built (nullopt: another part's).
    std::vector<std::vector<std::optional<SectionStats>>> sections;
    bool complete = true;  ///< false if stopped early
};

/// \brief Traces the share \p shard of the run \p params describes (as simulate()),
/// returning its tallies. Throws Error for invalid parameters or shard.
Sim2dTallies trace_tallies(const Sim2dParams& params, const Shard& shard,
                           const std::atomic<bool>* stop = nullptr);

/// \brief The results of complete tallies (one part, or all parts merged): the
/// distributions normalised by the rays traced, as simulate() returns them.
Sim2dRun normalise(const Sim2dParams& params, const Sim2dTallies& tallies);

/// \brief Adds up the N shards of a run, in any order, one at a time (it holds the total
/// and no part): integer sums, so exactly the unsharded run's tallies.
class TallyMerger {
public:
    explicit TallyMerger(const Sim2dParams& params);
    /// Adds \p part. Throws Error for a part of another shard count than the first, a
    /// shard given twice, an incomplete part, tallies of another shape than the
    /// parameters give, or a packing two parts built differently.
    void add(const Sim2dTallies& part);
    /// The whole run's tallies. Throws Error for a missing shard, a packing no part
    /// built, or rays that do not add up to the parameters' count.
    Sim2dTallies finish();

private:
    Sim2dParams m_params;
    int m_count = 0;
    std::vector<bool> m_seen;
    Sim2dTallies m_total;
};

/// All of \p parts through a TallyMerger.
Sim2dTallies merge_tallies(const Sim2dParams& params,
                           const std::vector<Sim2dTallies>& parts);

/// \brief Runs the cross-section simulation: for every fiber radius (or the single or
/// given section) and every theta_i, traces `configs` x `rays` rays, tallying every
/// sigma_a from the same paths (a ray's weight is exp(-sigma_a L) for its in-fiber 3D
/// length L).
///
/// Work is split into (configuration, ray batch) units, each with its own RNG stream, and
/// tallied in fixed point, so the result depends on the seed only, not on the thread
/// count. If \p stop becomes true, units not yet started are skipped and the run returns
/// what finished, normalised by the rays actually traced, with complete = false.
/// The whole run in one part: normalise(params, trace_tallies(params, {1, 1}, stop)).
Sim2dRun simulate(const Sim2dParams& params, const std::atomic<bool>* stop = nullptr);

}  // namespace loom::sim2d
