#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include <loom/sim2d/simulation.h>

namespace loom::io {

/// \brief The `loom.sim2d/1` document of a run (docs/conventions.md): the schema,
/// every parameter, the bin count, whether the run completed, and one result per
/// (fiber radius, theta_i, sigma_a).
///
/// \param fibers_label "single", "random" or the circles file's path, as given.
nlohmann::ordered_json sim2d_to_json(const sim2d::Sim2dParams& params,
                                     const std::string& fibers_label,
                                     const sim2d::Sim2dRun& run);

/// \brief The `loom.sim2d-part/1` (`loom.sim3d-part/1`) document of one shard of a run
/// (docs/conventions.md): the schema, the run's parameters exactly as its `loom.sim2d/1`
/// would hold them, the shard "K/N", whether it completed, and its exact tallies: per
/// setting the rays, unscattered rays and the fixed-point histogram, lobe and lost
/// counts; per fiber radius and packing the fiber count and packing fraction of the
/// packings it built (null for the others').
nlohmann::ordered_json sim2d_part_to_json(const sim2d::Sim2dParams& params,
                                          const std::string& fibers_label,
                                          const sim2d::Sim2dTallies& tallies);

/// A shard read back: the run's parameters (a circles file's section reduced to its
/// boundary radius: enough to merge and write the result), as written and as values.
struct Sim2dPart {
    sim2d::Sim2dParams params;
    std::string fibers_label;
    nlohmann::json params_json;
    sim2d::Sim2dTallies tallies;
};

/// \brief Reads a `loom.sim2d-part/1` or `loom.sim3d-part/1` file. Throws Error naming
/// the file for unreadable or malformed JSON, another schema, parameters out of range
/// and tallies of another shape than its parameters give.
Sim2dPart read_sim2d_part(const std::filesystem::path& path);

/// What a fit needs from a `loom.sim2d/1` file.
struct Sim2dFile {
    double thread_radius = 0;  ///< R, the unit of length of the file's sigma_a
    double eta = 0;
    int bins = 0;
    int theta_bins = 0;  ///< loom.sim3d/1: longitudinal bins (intensity is [theta][phi])
    bool complete = true;
    /// fiber_radius, theta_i_deg, sigma_a, intensity, unscattered, absorbed, lost,
    /// mean_fibers, packing_fraction, rays of every result, in file order.
    std::vector<sim2d::Sim2dResult> results;
};

/// \brief Reads a `loom.sim2d/1` or `loom.sim3d/1` file (the 3D intensities flattened
/// theta-major, as in Sim2dResult). Throws Error naming the file for unreadable or
/// malformed JSON, a different schema, and missing, mistyped or inconsistent fields.
Sim2dFile read_sim2d_file(const std::filesystem::path& path);

}  // namespace loom::io
