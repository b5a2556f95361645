#pragma once

#include <functional>
#include <span>
#include <vector>

namespace loom::fit {

/// Settings of minimize_adam().
struct AdamOptions {
    int max_iterations = 3000;
    double beta1 = 0.9, beta2 = 0.999, epsilon = 1e-8;  ///< Kingma & Ba 2015 defaults
    /// Convergence: the best loss has not dropped by a relative `tolerance` within
    /// `patience` iterations. The learning rates are then multiplied by `lr_factor` and
    /// the moments reset, at most `lr_reductions` times; the next plateau ends the run.
    int patience = 40;
    double tolerance = 1e-4;
    int lr_reductions = 2;
    double lr_factor = 0.25;
};

struct AdamResult {
    std::vector<double> u;   ///< the best point seen
    double loss = 0;         ///< the loss there
    int iterations = 0;      ///< objective evaluations
    bool converged = false;  ///< stopped on the plateau test, not on max_iterations
};

/// The loss at u; writes dloss/du into the gradient span (same size as u).
using Objective =
    std::function<double(std::span<const double> u, std::span<double> grad)>;

/// \brief Minimises \p objective from \p u0 with Adam (Kingma & Ba 2015) and a
/// per-variable learning rate, returning the best point seen. A non-finite loss or
/// gradient counts as a plateau: the run returns to the best point with smaller steps.
AdamResult minimize_adam(const Objective& objective, std::vector<double> u0,
                         std::span<const double> learning_rates,
                         const AdamOptions& options);

}  // namespace loom::fit
