#pragma once

#include <array>
#include <cmath>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <loom/fiber/fiber_frame.h>
#include <loom/fiber/lobes.h>
#include <loom/fiber/thread.h>
#include <loom/fit/azimuthal_curve.h>
#include <loom/fit/parameters.h>

namespace loom::fit {

/// The azimuthal models that `loom fit` compares (docs/fitting.md).
enum class ModelKind {
    /// The thread BCSDF S_t (supplement eq. 4): R, TT, TRT lobes with free scale
    /// factors lambda_p (constants, or eq. 5 in cos theta_i when joint), free azimuthal
    /// roughnesses beta_p and a free effective sigma_a.
    Thread,
    /// Our reconstruction of the ply-level model of Zhu et al. 2023: a single fiber's R
    /// (uniform in azimuth), TT and TRT (one logistic roughness), plus a backscatter lobe
    /// uniform over the back half-plane whose energy is the dual-scattering aggregate
    /// A_b(a_f, a_b) of the fiber's forward and backward albedos (Zinke et al. 2008,
    /// "Dual Scattering Approximation for Fast Multiple Scattering in Hair"),
    /// times a free density factor d_b. Free: sigma_a, beta, d_b.
    ZhuLike,
    /// The supplement's ablation of Zhu et al.: the same fiber lobes, the backscatter
    /// lobe
    /// a Gaussian around dphi = 0 with free energy and width, no aggregation terms.
    /// Free: sigma_a, beta, backscatter energy and width.
    ZhuImproved,
};

/// "thread", "zhu", "zhu-improved".
std::string model_name(ModelKind kind);
/// The inverse of model_name(); throws Error for an unknown name.
ModelKind parse_model(const std::string& name);

/// Energy of a target histogram in the forward (|phi_s| < 90 deg) and back half-planes,
/// and a starting sigma_a (per unit thread radius): what initial guesses are made from.
struct TargetSummary {
    double forward = 0, back = 0;
    double sigma_a_guess = 0.01;
};

/// \brief One model's azimuthal curves at a set of incidence angles, all from one
/// parameter vector: a single angle for a per-angle fit, several for a joint fit (where
/// the thread's lambda_p follow eq. 5).
class AzimuthalModel {
public:
    /// \param summaries  one per geometry: initial guesses come from the targets.
    /// \param theta_bins > 0 for sim3d targets: the curves are then [theta_o][phi] and
    ///                   the thread's longitudinal roughnesses alpha_0..2 and its tilt
    ///                   are fitted too (Thread model only).
    AzimuthalModel(ModelKind kind, bool joint, std::vector<AzimuthalGeometry> geometries,
                   std::span<const TargetSummary> summaries, int theta_bins = 0);

    ModelKind kind() const { return m_kind; }
    int theta_bins() const { return m_theta_bins; }
    bool joint() const { return m_joint; }
    const std::vector<ParameterSpec>& parameters() const { return m_parameters; }
    const std::vector<AzimuthalGeometry>& geometries() const { return m_geometries; }

    /// \brief The model's curve at geometry \p angle for parameter values \p x, in sim2d
    /// bin order, as energy per radian per incident ray (the unit of a sim2d histogram).
    /// With theta bins, the sim3d layout and unit: [theta_o bin][phi bin], energy per
    /// radian of phi and of theta_o, lobe p's azimuthal curve times its longitudinal
    /// distribution M_p(theta_i, theta_o') cos theta_o averaged over each theta_o bin,
    /// theta_o' the outgoing angle tilted for lobe p as ThreadBcsdf tilts it.
    ///
    /// On T = Dual<K> the curve carries exact derivatives with respect to whatever \p x
    /// carries: the bin integrals are computed in double together with their partial
    /// derivatives (logistic scale, Gaussian width, sigma_a) and joined to x's
    /// derivatives by the chain rule.
    template <typename T>
    std::vector<T> curve(std::span<const T> x, int angle) const;

    /// The thread BCSDF for fitted values \p x (Thread model only): sigma_a in every
    /// channel, the lambdas as fitted, longitudinal roughnesses at \p beta_m and tilt 0
    /// unless fitted (azimuthal targets do not constrain them).
    fiber::ThreadParams<double, 3> thread_params(std::span<const double> x,
                                                 double beta_m = 0.3) const;

    /// Gauss-Legendre points per theta_o bin in the longitudinal bin averages.
    static constexpr int LongitudinalPoints = 4;

private:
    /// value + sum_i partial_i (x_i - value(x_i)): a T with value \p value whose
    /// derivatives are those of x_i times partial_i. Exact for the chain rule.
    template <typename T>
    static T linearised(double value, double partial1, const T& x1, double partial2 = 0,
                        const T* x2 = nullptr) {
        T r = T(value) + T(partial1) * (x1 - T(value_of(x1)));
        if (x2) r += T(partial2) * (*x2 - T(value_of(*x2)));
        return r;
    }

    /// \brief The thread at fitted values \p x (Thread model only), set by the
    /// parameters' names (fiber/thread.h's, sigma_a grey); the rest at their defaults.
    template <typename T>
    fiber::ThreadParams<T, 1> thread_at(std::span<const T> x) const;
    /// The thread's three lobes' curves (dphi order, bin masses).
    template <typename T>
    std::array<std::vector<T>, 3> thread_lobes(const fiber::ThreadParams<T, 1>& t,
                                               const AzimuthalGeometry& g) const;
    /// Lobe p's longitudinal distribution averaged over each theta_o bin, per radian,
    /// for roughness \p alpha and the tilt terms of fiber::scale_tilt_terms.
    template <typename T>
    std::vector<T> longitudinal_bins(
        int p, const T& alpha, const std::pair<std::array<T, 3>, std::array<T, 3>>& tilt,
        double theta_i_deg) const;
    template <typename T>
    std::vector<T> zhu_curve(std::span<const T> x, const AzimuthalGeometry& g) const;

    ModelKind m_kind;
    bool m_joint;
    int m_theta_bins;
    std::vector<AzimuthalGeometry> m_geometries;
    std::vector<ParameterSpec> m_parameters;
};

template <typename T>
std::vector<T> AzimuthalModel::curve(std::span<const T> x, int angle) const {
    LOOM_DCHECK(x.size() == m_parameters.size());
    const AzimuthalGeometry& g = m_geometries[angle];
    const T inv_width = T(1 / g.bin_width);
    // Masses in dphi bins become densities per radian in sim2d bins.
    auto to_sim2d = [&](const std::vector<T>& dphi_masses) {
        std::vector<T> out(dphi_masses.size());
        for (int k = 0; k < g.bins; ++k)
            out[k] = dphi_masses[fiber::sim2d_bin_to_dphi_bin(k, g.bins)] * inv_width;
        return out;
    };
    if (m_kind != ModelKind::Thread) return to_sim2d(zhu_curve(x, g));

    const fiber::ThreadParams<T, 1> thread = thread_at(x);
    std::array<std::vector<T>, 3> lobes = thread_lobes(thread, g);
    if (m_theta_bins == 0) {
        for (int j = 0; j < g.bins; ++j) lobes[0][j] += lobes[1][j] + lobes[2][j];
        return to_sim2d(lobes[0]);
    }
    std::vector<T> out(size_t(m_theta_bins) * size_t(g.bins), T(0));
    const auto tilt = fiber::scale_tilt_terms(T(radians(thread.tilt)));
    for (int p = 0; p < 3; ++p) {
        std::vector<T> phi = to_sim2d(lobes[p]);
        std::vector<T> theta =
            longitudinal_bins(p, thread.beta_m[size_t(p)], tilt, g.theta_i_deg);
        for (int t = 0; t < m_theta_bins; ++t)
            for (int k = 0; k < g.bins; ++k)
                out[size_t(t) * g.bins + k] += theta[t] * phi[k];
    }
    return out;
}

template <typename T>
fiber::ThreadParams<T, 1> AzimuthalModel::thread_at(std::span<const T> x) const {
    LOOM_DCHECK(m_kind == ModelKind::Thread && x.size() == m_parameters.size());
    fiber::ThreadParams<T, 1> t;
    t.eta = T(m_geometries.front().eta);
    t.scale.form = m_joint ? fiber::ScaleForm::Eq5 : fiber::ScaleForm::Constant;
    for (size_t i = 0; i < x.size(); ++i) {
        [[maybe_unused]] const bool named =
            fiber::set_param(t, m_parameters[i].name, x[i]);
        LOOM_DCHECK(named);
    }
    return t;
}

template <typename T>
std::array<std::vector<T>, 3> AzimuthalModel::thread_lobes(
    const fiber::ThreadParams<T, 1>& t, const AzimuthalGeometry& g) const {
    using std::exp;
    // The scale factors at theta_i: eq. 5 when joint, else the constants.
    const std::array<T, 3> lambda =
        m_joint ? t.scale(T(std::cos(radians(g.theta_i_deg)))) : t.scale.lambda;
    const T& sigma_a = t.sigma_a[0];
    const double sigma = value_of(sigma_a);
    const size_t nh = g.h.size();
    std::vector<double> one(nh, 1.0), zero(nh, 0.0), tr(nh), dtr(nh);
    for (size_t k = 0; k < nh; ++k) {
        tr[k] = exp(-sigma * g.chord[k]);
        dtr[k] = -g.chord[k] * tr[k];
    }
    std::array<std::vector<T>, 3> out;
    for (int p = 0; p < 3; ++p) {
        T s = fiber::azimuthal_scale(T(t.beta_n[size_t(p)]));
        LobeMasses m = p == 0 ? logistic_lobe_masses(g, p, value_of(s), one, zero)
                              : logistic_lobe_masses(g, p, value_of(s), tr, dtr);
        out[p].resize(g.bins);
        for (int j = 0; j < g.bins; ++j)
            out[p][j] =
                lambda[p]
                * linearised(m.mass[j], m.d_scale[j], s, m.d_sigma_a[j], &sigma_a);
    }
    return out;
}

template <typename T>
std::vector<T> AzimuthalModel::longitudinal_bins(
    int p, const T& alpha, const std::pair<std::array<T, 3>, std::array<T, 3>>& tilt,
    double theta_i_deg) const {
    using std::cos, std::sin;
    // 4-point Gauss-Legendre nodes and weights on [-1, 1].
    static constexpr double nodes[LongitudinalPoints] = {
        -0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526};
    static constexpr double weights[LongitudinalPoints] = {
        0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538};
    const fiber::LongitudinalLobe<T> lobe(fiber::longitudinal_variance(alpha));
    const double ti = radians(theta_i_deg), width = Pi / m_theta_bins;
    const T sin_i = T(sin(ti)), cos_i = T(cos(ti));
    std::vector<T> out(size_t(m_theta_bins), T(0));
    for (int t = 0; t < m_theta_bins; ++t) {
        const double mid = -PiOver2 + (t + 0.5) * width;
        for (int q = 0; q < LongitudinalPoints; ++q) {
            const double theta = mid + 0.5 * width * nodes[q];
            const auto [sin_o, cos_o] = fiber::tilted_outgoing(
                p, T(sin(theta)), T(cos(theta)), tilt.first, tilt.second);
            // M(theta_i, theta_o') cos theta_o: energy per radian of theta_o.
            out[t] +=
                T(0.5 * weights[q] * cos(theta)) * lobe.eval(cos_i, cos_o, sin_i, sin_o);
        }
    }
    return out;
}

template <typename T>
std::vector<T> AzimuthalModel::zhu_curve(std::span<const T> x,
                                         const AzimuthalGeometry& g) const {
    using std::exp;
    // Parameters: sigma_a, beta, then d_b (ZhuLike) or energy, width (ZhuImproved).
    const T& sigma_a = x[0];
    const double sigma = value_of(sigma_a);
    T s = fiber::azimuthal_scale(T(x[1]));
    const size_t nh = g.h.size();
    // Chiang's single-fiber attenuations: A_1 = (1-f)^2 T, A_2 = (1-f)^2 f T^2.
    std::vector<double> a1(nh), da1(nh), a2(nh), da2(nh);
    double mean_f = 0;
    for (size_t k = 0; k < nh; ++k) {
        double f = g.fresnel[k], t = exp(-sigma * g.chord[k]);
        a1[k] = sqr(1 - f) * t;
        da1[k] = -g.chord[k] * a1[k];
        a2[k] = sqr(1 - f) * f * t * t;
        da2[k] = -2 * g.chord[k] * a2[k];
        mean_f += f / double(nh);
    }
    LobeMasses tt = logistic_lobe_masses(g, 1, value_of(s), a1, da1);
    LobeMasses trt = logistic_lobe_masses(g, 2, value_of(s), a2, da2);
    std::vector<double> full = uniform_masses(g.bins, Pi);
    std::vector<double> back_half = uniform_masses(g.bins, PiOver2);

    std::vector<T> out(g.bins);
    T forward = T(0), back = T(0);
    for (int j = 0; j < g.bins; ++j) {
        out[j] = T(mean_f * full[j])
                 + linearised(tt.mass[j], tt.d_scale[j], s, tt.d_sigma_a[j], &sigma_a)
                 + linearised(trt.mass[j], trt.d_scale[j], s, trt.d_sigma_a[j], &sigma_a);
        // The share of bin j in the back half-plane |dphi| < pi/2.
        double share = back_half[j] * Pi / g.bin_width;
        back += out[j] * T(share);
        forward += out[j] * T(1 - share);
    }
    if (m_kind == ModelKind::ZhuLike) {
        // Dual-scattering backscatter energy (Zinke et al. 2008).
        T af = value_of(forward) < 0.999 ? forward : T(0.999);
        T q = T(1) - sqr(af);
        T ab = back * sqr(af) / q + back * sqr(back) * sqr(af) / (q * q * q);
        T energy = x[2] * ab;
        for (int j = 0; j < g.bins; ++j) out[j] += energy * T(back_half[j]);
    } else {
        std::vector<double> gauss, d_gauss;
        backscatter_gaussian_masses(g.bins, value_of(x[3]), gauss, d_gauss);
        for (int j = 0; j < g.bins; ++j)
            out[j] += x[2] * linearised(gauss[j], d_gauss[j], x[3]);
    }
    return out;
}

}  // namespace loom::fit
