#pragma once

#include <array>
#include <string>

#include <nlohmann/json.hpp>

namespace loom::serve {

/// \brief What the page of `loom serve` sets: the weave, the two thread families, the
/// view (docs/serve.md has the JSON). Threads and WIF drafts are named by id: a preset's
/// ("sim3d", "capture"; Threads) or an upload's ("upload-3"); a WIF pattern is "wif:" and
/// its upload's id.
struct ClothSettings {
    std::string pattern =
        "plain";  ///< a built-in draft (yarn::builtin_draft) or "wif:ID"
    /// Coarse enough to see the weave on the 60 mm cylinder at the default size.
    double ends_per_cm = 12, picks_per_cm = 12;
    double thickness = 0.9;  ///< threads this many times as thick as their spacing
    std::string warp = "capture", weft = "sim3d";
    /// Colour of the light a thread lets through, per channel in (0, 1]: added to its
    /// absorption as -ln(tint) / (pi / 2), pi / 2 the mean chord of a unit circle.
    std::array<double, 3> warp_tint{1, 1, 1}, weft_tint{1, 1, 1};
    bool flat = false;          ///< the cloth flat, else on the cylinder
    double light_turn_deg = 0;  ///< the light turned about the vertical axis
    int res = 384;              ///< square image size, pixels
};

/// \brief \p base with the fields \p patch holds replaced, each checked: a one-line
/// loom::Error naming the field for an unknown field, a wrong type or a value out of
/// range (ids are checked by the caller, which knows them).
ClothSettings updated(const ClothSettings& base, const nlohmann::json& patch);

nlohmann::json to_json(const ClothSettings& s);

}  // namespace loom::serve
