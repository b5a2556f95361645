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
    double helix_radius = 0;  ///< R_ply: the helix's semi-axis along the cloth normal
    double helix_width = 0;   ///< the helix's semi-axis in the cloth plane
    double ply_radius = 0;    ///< each ply's tube radius
    int turns = 0;            ///< whole turns per period
    std::vector<BsplineFit>
        plies;  ///< control points c_{-1}..c_{n+1} (fit_periodic_bspline)
};

/// \brief K plies around every yarn of \p patch: ply tubes of radius
/// r = h sin(pi/K) / (1 + sin(pi/K)) packed in the yarn's half-height h, on an
/// elliptical helix of semi-axes h - r along the cloth normal and w - r in the cloth
/// plane (w the half-width; a circle of radius R - r for round yarns), so the plies fill
/// the yarn's cross-section. K = 1 is the yarn itself, a round tube of radius h. Frames
/// by periodic parallel transport with z as the cloth normal (the frame normal stays near
/// z, the binormal in the cloth plane); fitted as periodic uniform cubic B-splines that
/// tile with the patch.
std::vector<PliedYarn> ply_patch(const Patch& patch, const PlyLayout& layout);

/// \brief The sharpest turn of any ply of \p plies, radians: the largest angle between
/// two consecutive chords of a ply sampled \p per_segment times per B-spline segment (32
/// chords per turn with ply_patch()'s 8 control points per turn). A ply around a smoothly
/// bent yarn turns little more than its helix does, 4 to 11 degrees per chord for round
/// yarns at the default pitch; where the yarn kinks more tightly than its helix radius
/// the offset curve folds into a cusp, which the fitted spline rounds into a sharp turn
/// (about 40 degrees per chord at a 90-degree corner of a round yarn). Throws Error
/// unless per_segment is in [1, 64].
double sharpest_ply_turn(const std::vector<PliedYarn>& plies, int per_segment = 4);

}  // namespace loom::yarn
