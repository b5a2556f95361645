#pragma once

#include <Eigen/Core>
#include <array>
#include <filesystem>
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

/// One ply of a loom.patch/1 file.
struct PatchPly {
    bool warp = true;
    double radius = 0;
    std::vector<std::array<double, 3>> control;
};

/// What the `patch` shape and the `fabric` bsdf read from a loom.patch/1 file.
struct PatchFile {
    Eigen::Vector3d a, b;  ///< lattice vectors
    std::vector<PatchPly> plies;
};

/// \brief Reads the lattice and the plies of a loom.patch/1 file (what patch_to_json
/// writes; the other fields are not read). Throws Error naming the file (and
/// "yarns[i].plies[j]") for unreadable or malformed JSON, another schema, a missing or
/// mistyped field, a role other than warp or weft, a radius that is not > 0, a ply of
/// fewer than 4 control points, a number beyond 1e15 in magnitude, and no plies at all.
PatchFile read_patch_file(const std::filesystem::path& path);

}  // namespace loom::io
