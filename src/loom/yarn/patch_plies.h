#pragma once

#include <vector>

#include <loom/yarn/patch.h>
#include <loom/yarn/plies.h>

namespace loom::yarn {

/// How a patch's yarns are split into twisted plies.
struct PlyLayout {
    int count = 2;      ///< K plies per yarn (1: the yarn itself)
    double pitch = 0;   ///< centerline length per turn, mm; 0: 8 yarn radii. Sign: twist
    int per_turn = 24;  ///< ply points per turn before the B-spline fit
    int controls_per_turn = 8;  ///< B-spline control points per turn of the ply

    /// Throws Error naming the first setting out of range.
    void validate() const;
};

/// The plies of one patch yarn, as periodic uniform B-splines.
struct PliedYarn {
    double helix_radius = 0;  ///< R_ply
    double ply_radius = 0;    ///< each ply's tube radius
    int turns = 0;            ///< whole turns per period
    std::vector<BsplineFit>
        plies;  ///< control points c_{-1}..c_{n+1} (fit_periodic_bspline)
};

/// \brief K plies around every yarn of \p patch: ply tubes of radius
/// r = R sin(pi/K) / (1 + sin(pi/K)) packed in the yarn radius R on a helix of radius
/// R - r (for K = 1 the yarn itself), frames by periodic parallel transport with z as
/// the cloth normal, fitted as periodic uniform cubic B-splines that tile with the patch.
std::vector<PliedYarn> ply_patch(const Patch& patch, const PlyLayout& layout);

}  // namespace loom::yarn
