#include <cmath>

#include <loom/core/error.h>
#include <loom/fit/adam.h>
#include <loom/math/scalar.h>

namespace loom::fit {

AdamResult minimize_adam(const Objective& objective, std::vector<double> u0,
                         std::span<const double> learning_rates,
                         const AdamOptions& options) {
    const size_t n = u0.size();
    LOOM_DCHECK(learning_rates.size() == n);
    std::vector<double> u = std::move(u0), grad(n), m(n, 0.0), v(n, 0.0);
    std::vector<double> lr(learning_rates.begin(), learning_rates.end());
    AdamResult best{u, Infinity, 0, false};
    int since_improvement = 0, reductions = 0, step = 0;

    for (int it = 0; it < options.max_iterations; ++it) {
        double loss = objective(u, grad);
        best.iterations = it + 1;
        bool finite = std::isfinite(loss);
        for (double g : grad) finite = finite && std::isfinite(g);

        if (finite && loss < best.loss * (1 - options.tolerance)) {
            since_improvement = 0;
        } else {
            ++since_improvement;
        }
        if (finite && loss < best.loss) {
            best.u = u;
            best.loss = loss;
        }
        if (!finite || since_improvement >= options.patience) {
            if (reductions == options.lr_reductions) {
                best.converged = finite;
                break;
            }
            ++reductions;
            for (double& r : lr) r *= options.lr_factor;
            u = best.u;
            std::fill(m.begin(), m.end(), 0.0);
            std::fill(v.begin(), v.end(), 0.0);
            since_improvement = 0;
            step = 0;
            continue;
        }

        ++step;
        const double c1 = 1 - std::pow(options.beta1, step);
        const double c2 = 1 - std::pow(options.beta2, step);
        for (size_t i = 0; i < n; ++i) {
            m[i] = options.beta1 * m[i] + (1 - options.beta1) * grad[i];
            v[i] = options.beta2 * v[i] + (1 - options.beta2) * grad[i] * grad[i];
            u[i] -= lr[i] * (m[i] / c1) / (std::sqrt(v[i] / c2) + options.epsilon);
        }
    }
    return best;
}

}  // namespace loom::fit
