#pragma once

// Shared statistical harness of the physics tests: the chi-square goodness-of-fit test of
// a sampling routine against its density (after pbrt-v4's Chi2Test and Mitsuba 3's
// chi2.py), and the distribution functions it needs.

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <loom/core/rng.h>
#include <loom/math/vec.h>

namespace loom::test {

/// Regularised upper incomplete gamma function Q(a, x) = Gamma(a, x) / Gamma(a): a series
/// for x < a + 1, a continued fraction (modified Lentz) otherwise.
inline double gamma_q(double a, double x) {
    if (x <= 0) return 1;
    const double log_prefix = -x + a * std::log(x) - std::lgamma(a);
    if (x < a + 1) {
        double term = 1 / a, sum = term;
        for (int n = 1; n < 10000 && std::abs(term) > 1e-15 * std::abs(sum); ++n) {
            term *= x / (a + n);
            sum += term;
        }
        return 1 - sum * std::exp(log_prefix);
    }
    const double tiny = 1e-300;
    double b = x + 1 - a, c = 1 / tiny, d = 1 / b, h = d;
    for (int i = 1; i < 10000; ++i) {
        double an = -i * (i - a);
        b += 2;
        d = an * d + b;
        if (std::abs(d) < tiny) d = tiny;
        c = b + an / c;
        if (std::abs(c) < tiny) c = tiny;
        d = 1 / d;
        double delta = d * c;
        h *= delta;
        if (std::abs(delta - 1) < 1e-15) break;
    }
    return std::exp(log_prefix) * h;
}

/// P(X >= chi2) for a chi-square variable with \p dof degrees of freedom.
inline double chi2_survival(double chi2, double dof) {
    return gamma_q(dof / 2, chi2 / 2);
}

/// Outcome of a chi-square test: the p-value and a description for failure messages.
struct Chi2Result {
    double p_value;
    std::string summary;
};

/// \brief Chi-square test of directions on the unit sphere against a solid-angle density.
///
/// Directions are binned in equal-area coordinates around a pole axis: (w.x, atan2(w.z,
/// w.y)) around x, the fiber axis of fiber_frame.h (default), or (w.z, atan2(w.y, w.x))
/// around z, for hemispherical densities whose z = 0 edge must fall on a bin boundary.
/// In both dw = d(cos) d(phi). Expected counts come from
/// integrating \p pdf over each bin with composite 3-point Gauss-Legendre
/// rules (no evaluations on bin edges, where hemispherical densities jump); bins
/// expecting fewer than 5 samples are pooled, as in pbrt-v4's Chi2Test.
///
/// \param sample Draws one direction (nullopt = the sampler failed; such draws are
/// counted
///               as lost mass, which the test then detects).
/// \param pdf    Density per unit solid angle.
inline Chi2Result chi2_test_sphere(
    const std::function<std::optional<Vec3<double>>(Rng&)>& sample,
    const std::function<double(const Vec3<double>&)>& pdf, int n_samples, int theta_bins,
    int phi_bins, std::uint64_t seed, int subdivisions = 4, int pole = 0) {
    // (cos, phi) <-> direction for the chosen pole.
    auto coords = [pole](const Vec3<double>& w) {
        return pole == 0 ? std::pair(w.x, std::atan2(w.z, w.y))
                         : std::pair(w.z, std::atan2(w.y, w.x));
    };
    auto direction = [pole](double c, double phi) {
        double r = std::sqrt(std::max(0.0, 1 - c * c));
        return pole == 0 ? Vec3<double>(c, r * std::cos(phi), r * std::sin(phi))
                         : Vec3<double>(r * std::cos(phi), r * std::sin(phi), c);
    };
    const int n_bins = theta_bins * phi_bins;
    std::vector<double> observed(n_bins, 0.0), expected(n_bins, 0.0);
    Rng rng(seed, 0);
    for (int i = 0; i < n_samples; ++i) {
        auto w = sample(rng);
        if (!w) continue;
        auto [c, phi] = coords(*w);
        double u = (c + 1) / 2;
        double v = (phi + Pi) / (2 * Pi);
        int iu = std::clamp(int(u * theta_bins), 0, theta_bins - 1);
        int iv = std::clamp(int(v * phi_bins), 0, phi_bins - 1);
        observed[iu * phi_bins + iv] += 1;
    }
    // Gauss-Legendre nodes and weights on [0, 1], repeated over `subdivisions` pieces.
    std::vector<std::pair<double, double>> rule;
    const double g = std::sqrt(0.6) / 2;
    for (int k = 0; k < subdivisions; ++k)
        for (auto [x, w] : {std::pair(0.5 - g, 5.0 / 18), std::pair(0.5, 8.0 / 18),
                            std::pair(0.5 + g, 5.0 / 18)})
            rule.emplace_back((k + x) / subdivisions, w / subdivisions);
    const double du = 2.0 / theta_bins, dv = 2 * Pi / phi_bins;
    for (int iu = 0; iu < theta_bins; ++iu)
        for (int iv = 0; iv < phi_bins; ++iv) {
            double sum = 0;
            for (auto [a, wa] : rule)
                for (auto [b, wb] : rule)
                    sum +=
                        wa * wb * pdf(direction(-1 + du * (iu + a), -Pi + dv * (iv + b)));
            expected[iu * phi_bins + iv] = sum * du * dv * n_samples;
        }

    // Pool the bins with small expectations (sorted ascending) until the pool reaches 5.
    std::vector<int> order(n_bins);
    for (int i = 0; i < n_bins; ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](int a, int b) { return expected[a] < expected[b]; });
    double pooled_obs = 0, pooled_exp = 0, chi2 = 0;
    int dof = 0;
    for (int i : order) {
        if (expected[i] == 0) {
            if (observed[i] > n_samples * 1e-5)
                return {0.0, "samples in a bin of zero density"};
            continue;
        }
        if (expected[i] < 5) {
            pooled_obs += observed[i];
            pooled_exp += expected[i];
        } else if (pooled_exp > 0 && pooled_exp < 5) {
            pooled_obs += observed[i];
            pooled_exp += expected[i];
        } else {
            chi2 +=
                (observed[i] - expected[i]) * (observed[i] - expected[i]) / expected[i];
            ++dof;
        }
    }
    if (pooled_exp > 0) {
        chi2 += (pooled_obs - pooled_exp) * (pooled_obs - pooled_exp) / pooled_exp;
        ++dof;
    }
    dof -= 1;
    double p = dof > 0 ? chi2_survival(chi2, dof) : 1.0;
    return {p, "chi2 = " + std::to_string(chi2) + " with " + std::to_string(dof)
                   + " degrees of freedom, p = " + std::to_string(p)};
}

/// Significance of each of \p n_tests chi-square tests for an overall level \p alpha
/// (Sidak correction).
inline double sidak_level(double alpha, int n_tests) {
    return 1 - std::pow(1 - alpha, 1.0 / n_tests);
}

}  // namespace loom::test
