#pragma once

#include <atomic>
#include <functional>
#include <vector>

#include <loom/yarn/patch.h>

namespace loom::yarn {

/// \brief Material and solver settings of the yarn relaxation (after Leaf et al. 2018).
/// Energies are in units of the stretching stiffness times mm.
struct RelaxParams {
    double stretch = 1.0;  ///< k_s: E = k_s l0 (l / l0 - 1)^2 per segment
    double bend = 0.05;    ///< k_b: E = k_b |kappa b|^2 / l_bar per node (mm^2)
    /// k_c: E = k_c delta^3 / 3 per pair of segments of different yarns whose centerlines
    /// come delta inside (1 + margin)(w_a + w_b), w the half-widths, distances measured
    /// in the pair's contact metric (each axis scaled by the pair's half-axis sum along
    /// it, see relax.cpp's contact_scale), so that crossing yarns keep h_a + h_b apart
    /// vertically (h the half-heights). Yarns side by side (both warp or both weft),
    /// near parallel, meet node against segment instead (half weight each way): the
    /// closest points of two near-parallel segments jump from end to end, and the force
    /// with them.
    double contact = 3000;
    double contact_margin = 0.01;  ///< contact starts at (1 + margin)(w_a + w_b)
    double contraction = 0.9;      ///< rest length / initial length: the weaving tension
    /// k_p: E = k_p n zbar^2 per yarn of n nodes and mean height zbar. A periodic patch
    /// of a free sheet has soft out-of-plane undulations (whole yarns drifting up or down
    /// at the patch's wavelength) that only bending resists; this weak spring holds each
    /// yarn's mean height on the cloth's mid-plane, as a flat cloth is. Likewise, for a
    /// yarn with a lane (PatchYarn::lane), its mean position across (the reed's slot of
    /// a warp end, the beaten-in place of a pick): yarns that nearly fill their spacing
    /// could otherwise drift sideways, bunching at almost no cost.
    double plane = 0.01;
    /// The minimiser: Gauss-Newton steps with preconditioned conjugate gradients, or
    /// L-BFGS (first order, the solver of Loom's first versions).
    enum class Solver { GaussNewton, Lbfgs };
    Solver solver = Solver::GaussNewton;
    int max_iterations = 5000;
    double tolerance = 1e-6;  ///< converged when the largest force < tolerance x k_s
    int history = 8;          ///< L-BFGS pairs

    /// Throws Error naming the first setting out of range.
    void validate() const;
};

/// \brief The settings for a patch \p s times the size of the one \p p is for: bending
/// times s^2, contact over s^2, the mid-plane and lane springs over s, so that every
/// energy grows as s and the forces stay: the relaxed patch is the other's scaled by s,
/// reached in the same steps. Physically, threads s times as thick are as much stiffer
/// in bending relative to stretching (EI / EA grows as the radius squared).
RelaxParams at_scale(const RelaxParams& p, double s);

struct RelaxReport {
    double initial_energy = 0, energy = 0;
    double residual = 0;  ///< largest force component at the end (gradient infinity norm)
    int iterations = 0;
    bool converged = false;
    std::vector<double> energies;  ///< after every accepted step
};

/// \brief The elastic energy of \p patch: stretching and discrete-rod bending (curvature
/// binormal 2 e0 x e1 / (|e0||e1| + e0 . e1)) of every yarn, closed periodically by its
/// translated copy, a quadratic contact penalty between segments of different yarns (with
/// the periodic images of the patch), and the mid-plane spring. Rest lengths are the
/// patch's initial segment lengths \p rest (per yarn, per segment) times the contraction.
/// Writes the gradient (3 values per node, yarns in order) if \p grad is given.
double patch_energy(const Patch& patch, const std::vector<std::vector<double>>& rest,
                    const RelaxParams& params, std::vector<double>* grad);

/// The segment lengths of every yarn (the last segment closes onto the translated copy).
std::vector<std::vector<double>> segment_lengths(const Patch& patch);

/// One accepted step of relax(), for progress reports.
struct RelaxStep {
    int iteration = 0;
    double energy = 0;
    double residual = 0;  ///< largest force component
};

/// \brief Relaxes \p patch to equilibrium with params.solver (Gauss-Newton: see
/// gauss_newton.h; L-BFGS: two-loop recursion, strong Wolfe line search; with either the
/// energy decreases at every accepted step, up to its rounding), rest lengths from the
/// patch as given. The
/// lattice is kept, so the result tiles. Stops early when \p stop is set, leaving \p
/// patch at its lowest energy so far (the report not converged); calls \p progress after
/// every accepted step. Throws Error for invalid parameters.
RelaxReport relax(Patch& patch, const RelaxParams& params,
                  const std::atomic<bool>* stop = nullptr,
                  const std::function<void(const RelaxStep&)>& progress = {});

/// relax() with the rest lengths given (per yarn, per segment, before the contraction):
/// a patch refined from a relaxed coarser one keeps the rest lengths of its own initial
/// layout. Throws Error unless \p rest matches the patch's segments.
RelaxReport relax(Patch& patch, const std::vector<std::vector<double>>& rest,
                  const RelaxParams& params, const std::atomic<bool>* stop = nullptr,
                  const std::function<void(const RelaxStep&)>& progress = {});

/// The smallest distance between the centerline polylines of two different yarns (over
/// the periodic images, in the contact metric of RelaxParams::contact), divided by the
/// sum of their half-widths: >= 1 without interpenetration (for round yarns, the
/// distance over the sum of the radii). Segments whose first nodes lie farther apart
/// than 4 half-width sums plus their lengths are not searched (infinity when no pair is
/// nearer); through a periodic grid, in time linear in the number of nodes.
double min_clearance(const Patch& patch);

}  // namespace loom::yarn
