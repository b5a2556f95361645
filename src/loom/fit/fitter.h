#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <loom/fit/adam.h>
#include <loom/fit/models.h>

namespace loom::fit {

/// One simulated azimuthal distribution (a sim2d result) to fit.
struct FitTarget {
    double theta_i_deg = 0;
    std::vector<double> intensity;  ///< sim2d bin order, energy per radian per ray
    /// > 0: a sim3d target, intensity [theta_o bin][phi bin] (Sim2dResult's layout).
    int theta_bins = 0;
};

/// \brief Targets fitted with one parameter vector when the fit is joint: one thread
/// configuration (fiber radius, sigma_a) at several incidence angles.
struct TargetGroup {
    std::optional<double> fiber_radius;  ///< as in the sim2d file
    double sigma_a = 0;                  ///< the simulation's, per unit length
    double sigma_a_guess = 0.01;         ///< starting sigma_a, per unit thread radius
    std::vector<FitTarget> angles;
};

struct FitOptions {
    ModelKind model = ModelKind::Thread;
    bool joint = false;  ///< one fit per group over its angles, else one per angle
    double eta = 1.55;   ///< the simulation's fiber index
    int heights = 1000;  ///< offsets h across the width (supplement: 1000)
    int restarts = 4;    ///< restart 0 from the initial guess, the others perturbed
    double restart_spread =
        0.7;  ///< std. dev. of the perturbation in unconstrained space
    std::uint64_t seed = 0;
    AdamOptions adam;
};

/// How well a fitted model matches one target.
struct AngleFit {
    double theta_i_deg = 0;
    double relative_l2 = 0;     ///< ||model - target|| / ||target|| over the bins
    double max_abs = 0;         ///< max over bins of |model - target|
    std::vector<double> curve;  ///< the model, in the target's layout
    int theta_bins = 0;         ///< > 0: curve is [theta_o][phi] (sim3d)
};

struct FitResult {
    int group = 0;  ///< index into the target groups
    std::vector<ParameterSpec> parameters;
    std::vector<double> values;  ///< fitted values, in parameter order
    std::vector<AngleFit> angles;
    double loss = 0;     ///< mean over angles of the squared relative L2 error
    int iterations = 0;  ///< Adam iterations of the chosen restart
    int restart = 0;     ///< which restart won
    bool converged = false;
    double seconds = 0;  ///< wall time of all restarts of this fit
    /// Fitted thread BCSDF (Thread model only).
    std::optional<fiber::ThreadParams<double, 3>> thread;
};

/// The largest parameter count a model may have (the width of the dual numbers).
inline constexpr int MaxParameters = 16;

/// \brief Throws Error unless fit_groups can fit \p groups with \p options: targets
/// present, all on one grid of bins, finite, non-negative, not all zero, and with a
/// squared norm that a double holds; restarts and iterations in range. fit_groups checks
/// this first; callers may check before they announce the work.
void check_groups(const std::vector<TargetGroup>& groups, const FitOptions& options);

/// \brief Fits the model of \p options to every group (joint) or every target (per
/// angle) of \p groups with Adam on the loss (over the phi bins, or the (theta_o, phi)
/// bins of sim3d targets, which all targets must then share)
///   L = mean over angles of ||m - t||^2 / ||t||^2,
/// exact gradients coming from the model evaluated on Dual numbers.
///
/// Each fit runs options.restarts deterministic restarts and keeps the lowest loss; the
/// restarts of all fits run in parallel and are reduced in order, so results depend on
/// the seed only. Fits are returned in group order, then angle order. If \p stop becomes
/// true, fits not yet started are skipped (the returned list is then shorter; only
/// then). Throws Error for empty or malformed targets (including bins whose squared norm
/// overflows a double) and for a fit whose every restart ends with a non-finite loss.
std::vector<FitResult> fit_groups(const std::vector<TargetGroup>& groups,
                                  const FitOptions& options,
                                  const std::atomic<bool>* stop = nullptr);

}  // namespace loom::fit
