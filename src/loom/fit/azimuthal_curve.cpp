#include <cmath>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/fiber/lobes.h>
#include <loom/fit/azimuthal_curve.h>
#include <loom/math/fresnel.h>

namespace loom::fit {

namespace {

/// Logistic tails beyond this many scales are saturated (below e^-40 of the peak).
constexpr double SaturationScales = 40;

/// out_j = (acc_j + acc_{N-1-j}) / H: the mirror image of the h < 0 half, averaged.
std::vector<double> symmetrised(const std::vector<double>& acc, int heights) {
    const size_t n = acc.size();
    std::vector<double> out(n);
    for (size_t j = 0; j < n; ++j) out[j] = (acc[j] + acc[n - 1 - j]) / heights;
    return out;
}

double normal_cdf(double z) {
    return 0.5 * std::erfc(-z / std::sqrt(2.0));
}
double normal_pdf(double z) {
    return std::exp(-0.5 * z * z) / std::sqrt(2 * Pi);
}

}  // namespace

AzimuthalGeometry::AzimuthalGeometry(double theta_i_deg_, double eta_, int bins_,
                                     int heights_)
    : theta_i_deg(theta_i_deg_),
      eta(eta_),
      bins(bins_),
      bin_width(2 * Pi / bins_),
      heights(heights_) {
    require(std::isfinite(theta_i_deg) && std::abs(theta_i_deg) < 90,
            fmt::format("theta_i = {} deg is outside (-90, 90)", theta_i_deg),
            "azimuthal curve");
    require(std::isfinite(eta) && eta > 1 && eta <= 4,
            fmt::format("eta = {} is outside (1, 4]", eta), "azimuthal curve");
    require(bins >= 4 && bins <= 100000,
            fmt::format("{} bins is outside [4, 100000]", bins), "azimuthal curve");
    require(heights >= 2 && heights <= 1000000 && heights % 2 == 0,
            fmt::format("{} offsets: need an even count in [2, 1e6]", heights),
            "azimuthal curve");
    const double theta = radians(theta_i_deg);
    const double sin_theta = std::sin(theta), cos_theta = std::cos(theta);
    const int half = heights / 2;
    h.resize(half);
    chord.resize(half);
    fresnel.resize(half);
    for (auto& d : deflection) d.resize(half);
    for (int k = 0; k < half; ++k) {
        h[k] = (2.0 * k + 1) / heights;
        fiber::Chord<double> c = fiber::single_chord(h[k], sin_theta, cos_theta, eta);
        for (int p = 0; p < 3; ++p)
            deflection[p][k] =
                wrap_angle(fiber::lobe_deflection(p, c.gamma_o, c.gamma_t));
        chord[k] = c.length;
        fresnel[k] = fresnel_dielectric(cos_theta * std::cos(c.gamma_o), eta);
    }
}

// The fits spend nearly all their time here: built for AVX2 as well, picked at run time.
__attribute__((target_clones("avx2", "default"))) LobeMasses logistic_lobe_masses(
    const AzimuthalGeometry& g, int p, double s, std::span<const double> weight,
    std::span<const double> d_weight) {
    LOOM_DCHECK(p >= 0 && p < 3 && s > 0);
    LOOM_DCHECK(weight.size() == g.h.size() && d_weight.size() == g.h.size());
    const int n = g.bins;
    const double w = g.bin_width, inv_s = 1 / s, inv_s2 = inv_s * inv_s;
    // The trimmed distribution function Ft(x) = (F(x) - F_lo) / (1 - 2 F_lo), F the
    // logistic of scale s, F_lo = F(-pi); and its s-derivative
    // dFt = (dF - dF_lo) / (1 - 2 F_lo) + 2 (F - F_lo) dF_lo / (1 - 2 F_lo)^2, with
    // dF/ds = -F (1 - F) x / s^2.
    const double f_lo = 1 / (1 + std::exp(Pi * inv_s));
    const double df_lo = f_lo * (1 - f_lo) * Pi * inv_s2;
    const double inv_mass = 1 / (1 - 2 * f_lo);
    const double c_lo = df_lo * inv_mass, c_f = 2 * df_lo * inv_mass * inv_mass;
    // Wide lobes (pi / s <= 300): exp(-x/s) stays finite over [-pi, pi], and along a run
    // of edges it is a start value times q^j, q = exp(-w/s): one exp per offset.
    const bool wide = Pi * inv_s <= 300;
    std::vector<double> powers;
    if (wide) {
        powers.resize(n + 1);
        for (int j = 0; j <= n; ++j) powers[j] = std::exp(-j * w * inv_s);
    }

    // Per edge: sums over offsets of w Ft, w dFt and dw Ft; per bin: the weight of the
    // offsets whose wrap point mu + pi falls inside it (Ft jumps by -1 there).
    std::vector<double> sum_ft(n + 1, 0.0), sum_dft(n + 1, 0.0), sum_sigma(n + 1, 0.0);
    std::vector<double> wrap(n, 0.0), wrap_sigma(n, 0.0);
    std::vector<double> ft(n + 1), dft(n + 1);
    auto edge = [&](int j, double x, double e) {
        double f = 1 / (1 + e);
        double df = -f * (1 - f) * x * inv_s2;
        ft[j] = (f - f_lo) * inv_mass;
        dft[j] = df * inv_mass - c_lo + c_f * (f - f_lo);
    };
    for (size_t k = 0; k < g.h.size(); ++k) {
        if (weight[k] == 0 && d_weight[k] == 0) continue;
        // x_j = j w - mu wrapped into [-pi, pi]: x0 + j w before the wrap edge jw,
        // x0 + j w - 2 pi from it on.
        const double x0 = -g.deflection[p][k];
        int jw = std::min(n + 1, int(std::floor((Pi - x0) / w)) + 1);
        while (jw > 0 && x0 + (jw - 1) * w > Pi) --jw;
        while (jw <= n && x0 + jw * w <= Pi) ++jw;
        if (wide) {
            const double a = std::exp(-x0 * inv_s);
            for (int j = 0; j < jw; ++j) edge(j, x0 + j * w, a * powers[j]);
            if (jw <= n) {
                const double xw = x0 + jw * w - 2 * Pi, c = std::exp(-xw * inv_s);
                for (int j = jw; j <= n; ++j)
                    edge(j, xw + (j - jw) * w, c * powers[j - jw]);
            }
        } else {
            for (int j = 0; j <= n; ++j) {
                double x = x0 + j * w - (j >= jw ? 2 * Pi : 0.0);
                if (std::abs(x) >= SaturationScales * s) {
                    ft[j] = x < 0 ? 0.0 : 1.0;
                    dft[j] = 0;
                } else {
                    edge(j, x, std::exp(-x * inv_s));
                }
            }
        }
        const double wk = weight[k], dwk = d_weight[k];
        for (int j = 0; j <= n; ++j) {
            sum_ft[j] += wk * ft[j];
            sum_dft[j] += wk * dft[j];
            sum_sigma[j] += dwk * ft[j];
        }
        if (jw >= 1 && jw <= n) {
            wrap[jw - 1] += wk;
            wrap_sigma[jw - 1] += dwk;
        }
    }
    std::vector<double> mass(n), d_scale(n), d_sigma(n);
    for (int j = 0; j < n; ++j) {
        mass[j] = sum_ft[j + 1] - sum_ft[j] + wrap[j];
        d_scale[j] = sum_dft[j + 1] - sum_dft[j];
        d_sigma[j] = sum_sigma[j + 1] - sum_sigma[j] + wrap_sigma[j];
    }
    return {symmetrised(mass, g.heights), symmetrised(d_scale, g.heights),
            symmetrised(d_sigma, g.heights)};
}

void backscatter_gaussian_masses(int bins, double sigma, std::vector<double>& mass,
                                 std::vector<double>& d_sigma) {
    LOOM_DCHECK(sigma > 0);
    const double w = 2 * Pi / bins, inv_sigma2 = 1 / (sigma * sigma);
    // G(d): the untrimmed Gaussian's mass from 0 to d on the circle, for d in [0, 2 pi]
    // (past pi it continues from -pi), and dG/dsigma; Z = G(2 pi) is the trimmed mass.
    auto cumulative = [&](double d, double& dg) {
        auto part = [&](double a, double b) {  // mass of [a, b], and its derivative
            dg += -normal_pdf(b / sigma) * b * inv_sigma2
                  + normal_pdf(a / sigma) * a * inv_sigma2;
            return normal_cdf(b / sigma) - normal_cdf(a / sigma);
        };
        dg = 0;
        if (d <= Pi) return part(0, d);
        return part(0, Pi) + part(-Pi, d - 2 * Pi);
    };
    double dz = 0;
    const double z = cumulative(2 * Pi, dz);
    mass.assign(bins, 0.0);
    d_sigma.assign(bins, 0.0);
    double dg0 = 0, g0 = 0;
    for (int j = 0; j < bins; ++j) {
        double dg1 = 0, g1 = cumulative((j + 1) * w, dg1);
        mass[j] = (g1 - g0) / z;
        d_sigma[j] = (dg1 - dg0) / z - (g1 - g0) * dz / (z * z);
        g0 = g1;
        dg0 = dg1;
    }
}

std::vector<double> uniform_masses(int bins, double half_width) {
    const double w = 2 * Pi / bins;
    std::vector<double> mass(bins);
    auto overlap = [](double a, double b, double lo, double hi) {
        return std::max(std::min(b, hi) - std::max(a, lo), 0.0);
    };
    for (int j = 0; j < bins; ++j) {
        double a = j * w, b = (j + 1) * w;  // [0, x] and [2 pi - x, 2 pi]
        mass[j] =
            (overlap(a, b, 0, half_width) + overlap(a, b, 2 * Pi - half_width, 2 * Pi))
            / (2 * half_width);
    }
    return mass;
}

}  // namespace loom::fit
