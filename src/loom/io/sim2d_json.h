#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include <loom/sim2d/simulation.h>

namespace loom::io {

/// \brief The `loom.sim2d/1` document of a run (DESIGN.md; docs/formats.md): the schema,
/// every parameter, the bin count, whether the run completed, and one result per
/// (fiber radius, theta_i, sigma_a).
///
/// \param fibers_label "single", "random" or the circles file's path, as given.
nlohmann::ordered_json sim2d_to_json(const sim2d::Sim2dParams& params,
                                     const std::string& fibers_label,
                                     const sim2d::Sim2dRun& run);

}  // namespace loom::io
