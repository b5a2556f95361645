#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include <loom/core/error.h>
#include <loom/fit/levenberg_marquardt.h>

namespace loom::fit {

namespace {

bool finite(const NormalEquations& e) {
    bool ok = std::isfinite(e.loss);
    for (double v : e.jtj) ok = ok && std::isfinite(v);
    for (double v : e.jtr) ok = ok && std::isfinite(v);
    return ok;
}

}  // namespace

LevenbergMarquardtResult minimize_levenberg_marquardt(
    const LeastSquares& objective, std::vector<double> u0,
    const LevenbergMarquardtOptions& options) {
    const Eigen::Index n = Eigen::Index(u0.size());
    LevenbergMarquardtResult best{std::move(u0), 0, 0, false};
    if (options.stop && options.stop()) {
        best.loss = std::numeric_limits<double>::infinity();
        return best;
    }
    NormalEquations at = objective(best.u);
    best.evaluations = 1;
    best.loss = at.loss;
    if (!finite(at)) return best;
    LOOM_DCHECK(at.jtj.size() == std::size_t(n * n) && at.jtr.size() == std::size_t(n));
    double mu = options.initial_damping;
    while (best.evaluations < options.max_evaluations
           && !(options.stop && options.stop())) {
        const Eigen::Map<const Eigen::MatrixXd> jtj(at.jtj.data(), n, n);
        const Eigen::Map<const Eigen::VectorXd> jtr(at.jtr.data(), n);
        Eigen::MatrixXd a = jtj;
        // Marquardt's scaling, floored so a parameter the loss ignores still gets a
        // finite (tiny) step.
        const double floor = 1e-12 * std::max(jtj.diagonal().maxCoeff(), 1e-300);
        for (Eigen::Index i = 0; i < n; ++i)
            a(i, i) += mu * std::max(jtj(i, i), floor) + floor;
        const Eigen::VectorXd step = a.ldlt().solve(-jtr);
        std::vector<double> u = best.u;
        for (Eigen::Index i = 0; i < n; ++i) u[std::size_t(i)] += step[i];
        NormalEquations next = objective(u);
        ++best.evaluations;
        if (finite(next) && next.loss < best.loss) {
            const double drop = (best.loss - next.loss) / best.loss;
            best.u = std::move(u);
            best.loss = next.loss;
            at = std::move(next);
            mu = std::max(mu / 3, 1e-9);
            if (drop < options.tolerance || best.loss == 0
                || step.cwiseAbs().maxCoeff() < options.step_tolerance) {
                best.converged = true;
                break;
            }
        } else {
            mu = std::max(4 * mu, 1e-3);
            if (mu > 1e8) {
                best.converged = true;  // no descent left along any damped step
                break;
            }
        }
    }
    return best;
}

}  // namespace loom::fit
