#pragma once

#include <string>
#include <vector>

#include <loom/yarn/patch.h>
#include <loom/yarn/patch_plies.h>

namespace loom::io {

// A woven patch in other programs' formats, written by `loom weave` beside its
// loom.patch/1 (schemas/patch_json.h).

/// \brief Every ply as a Mitsuba 3 `bsplinecurve` text: one control point `x y z radius`
/// per line, an empty line after each curve (Mitsuba 3's curve file format).
std::string mitsuba_curves(const std::vector<yarn::PliedYarn>& plies);

/// \brief A preview mesh (Wavefront OBJ): each yarn's centerline as an elliptical tube of
/// its half-width and half-height, \p sides vertices around, one group per yarn.
std::string tube_obj(const yarn::Patch& patch, int sides = 8);

}  // namespace loom::io
