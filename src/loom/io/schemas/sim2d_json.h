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
