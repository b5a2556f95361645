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

/// \brief The uncertainty of the inverted parameters x(u) at the end of an inversion.
///
/// With the least-squares residuals' variance s^2 = loss / (m - n) (m residuals, n
/// parameters), the covariance of the unconstrained variables is
///   C_u = (J^T J / s^2 + I / 4)^-1,
/// the Gauss-Newton Hessian with a weak prior of standard deviation 2 on each u (the
/// logit maps saturate beyond that, so a direction no photo constrains comes out with
/// the spread of its whole box rather than an infinite one), and C_x = G C_u G^T with
/// G = dx/du. A parameter's scale is max(|x|, 1 % of its box); the loose directions
/// are the eigenvectors of C_x divided by the scales whose eigenvalues exceed
/// k_loose_relative_error^2.
///
/// \param normal    J^T J and the loss in the unconstrained variables (n x n)
/// \param residuals m, the number of residuals
/// \param specs     the parameters' names and boxes
/// \param x         the parameter values
/// \param dx_du     G, row-major n x n
Uncertainty uncertainty(const fit::NormalEquations& normal, int residuals,
                        std::span<const fit::ParameterSpec> specs,
                        std::span<const double> x, std::span<const double> dx_du);

}  // namespace loom::inverse
