#pragma once

// What the photos determine: each inverted parameter's standard error and the
// combinations of parameters the photos leave loose, from the Gauss-Newton normal
// equations at the inversion's end (a Laplace approximation of the posterior).

#include <span>
#include <string>
#include <vector>

#include <loom/fit/levenberg_marquardt.h>
#include <loom/fit/parameters.h>

namespace loom::inverse {

/// One inverted parameter and its standard error.
struct ParameterError {
    std::string name;
    double value = 0;
    double standard_error = 0;
};

/// \brief A combination of parameters the photos do not determine: a principal
/// direction of the relative covariance (parameters divided by their scale) along which
/// the relative standard error exceeds k_loose_relative_error.
struct LooseDirection {
    /// The direction's largest components (|weight| >= 0.3), largest first; unit overall.
    std::vector<std::pair<std::string, double>> weights;
    double relative_error = 0;  ///< the standard error along it, relative

    /// "sigma_a_g + 0.71 lambda_1 (+-45 %)"-like text.
    std::string describe() const;
};

/// What uncertainty() found.
struct Uncertainty {
    std::vector<ParameterError> parameters;  ///< in the inversion's order
    std::vector<LooseDirection> loose;       ///< loosest first
};

/// A direction is loose where its relative standard error exceeds this.
inline constexpr double k_loose_relative_error = 0.25;

/// The rise of the loss, relative, that a change of one standard error makes.
inline constexpr double k_tolerated_loss_rise = 0.01;

/// \brief The uncertainty of the inverted parameters x(u) at the end of an inversion.
///
/// A photo's residuals are neither independent nor pure noise (neighbouring pixels share
/// the model's misfit and the replay's samples), so the textbook variance loss / (m - n)
/// over m pixel residuals would make every parameter look determined to a fraction of a
/// percent. The standard error here is instead the change that raises the loss by
/// k_tolerated_loss_rise of itself, the other parameters refitted: with the Gauss-Newton
/// model loss(u) = loss + du^T J^T J du, the covariance of the unconstrained variables is
///   C_u = (J^T J / s^2 + I / 4)^-1,  s^2 = k_tolerated_loss_rise * loss,
/// with a weak prior of standard deviation 2 on each u (the logit maps saturate beyond
/// that, so a direction no photo constrains comes out with the spread of its whole box
/// rather than an infinite one), and C_x = G C_u G^T with G = dx/du. A parameter's scale
/// is max(|x|, 1 % of its box), or 10 % for a box around 0 (a tilt); the loose
/// directions are the eigenvectors of C_x divided by the scales whose eigenvalues exceed
/// k_loose_relative_error^2.
///
/// \param normal J^T J and the loss in the unconstrained variables (n x n)
/// \param specs  the parameters' names and boxes
/// \param x      the parameter values
/// \param dx_du  G, row-major n x n
Uncertainty uncertainty(const fit::NormalEquations& normal,
                        std::span<const fit::ParameterSpec> specs,
                        std::span<const double> x, std::span<const double> dx_du);

}  // namespace loom::inverse
