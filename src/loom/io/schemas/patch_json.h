#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <loom/yarn/patch_plies.h>
#include <loom/yarn/relax.h>

namespace loom::io {

/// \brief The `loom.patch/1` document (docs/conventions.md): lattice vectors, and per
/// yarn its role (warp/weft), thread index, colour (linear RGB), half-width and
/// half-height, centerline (one
/// period) and plies (tube radius, periodic uniform B-spline control points, fit error),
/// plus the relaxation report and \p params (what produced it). Lengths in mm.
nlohmann::ordered_json patch_to_json(const yarn::Patch& patch,
                                     const std::vector<yarn::PliedYarn>& plies,
                                     const yarn::RelaxReport& report,
                                     const nlohmann::ordered_json& params);

/// \brief Every ply as a Mitsuba 3 `bsplinecurve` text: one control point `x y z radius`
/// per line, an empty line after each curve (Mitsuba 3's curve file format).
std::string mitsuba_curves(const std::vector<yarn::PliedYarn>& plies);

/// \brief A preview mesh (Wavefront OBJ): each yarn's centerline as an elliptical tube of
/// its half-width and half-height, \p sides vertices around, one group per yarn.
std::string tube_obj(const yarn::Patch& patch, int sides = 8);

}  // namespace loom::io
