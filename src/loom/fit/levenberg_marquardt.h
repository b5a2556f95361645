#pragma once

#include <functional>
#include <span>
#include <vector>

namespace loom::fit {

/// A least-squares objective at one point: loss = sum_i r_i^2, and its Gauss-Newton
/// normal equations J^T J (row-major n x n) and J^T r, with J = dr/du.
struct NormalEquations {
    double loss = 0;
    std::vector<double> jtj;
    std::vector<double> jtr;
};

using LeastSquares = std::function<NormalEquations(std::span<const double> u)>;

/// Settings of minimize_levenberg_marquardt().
struct LevenbergMarquardtOptions {
    int max_evaluations = 20;
    double initial_damping = 1e-2;  ///< mu of the first step, relative to diag(J^T J)
    /// Converged when an accepted step lowers the loss by less than this, relative,
    double tolerance = 1e-5;
    /// ... or by a step no longer than this in any variable (a loss near zero).
    double step_tolerance = 1e-9;
    /// Checked before every evaluation; true ends the run at the best point so far.
    std::function<bool()> stop;
};

struct LevenbergMarquardtResult {
    std::vector<double> u;  ///< the best point seen
    double loss = 0;        ///< the loss there
    int evaluations = 0;
    bool converged = false;
};

/// \brief Minimises a sum of squares from \p u0 with Levenberg-Marquardt steps
/// (J^T J + mu diag(J^T J)) du = -J^T r, Marquardt's scaling (Nocedal & Wright 2006,
/// sec. 10.3), mu lowered 3x after an accepted step and raised 4x after a rejected one.
///
/// Where a loss has a long curved valley Adam crawls along it; the Gauss-Newton step
/// follows it in a few evaluations. A non-finite loss counts as a rejected step.
LevenbergMarquardtResult minimize_levenberg_marquardt(
    const LeastSquares& objective, std::vector<double> u0,
    const LevenbergMarquardtOptions& options);

}  // namespace loom::fit
