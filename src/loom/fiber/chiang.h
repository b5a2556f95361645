#pragma once

#include <array>
#include <cmath>
#include <optional>
#include <span>
#include <string_view>
#include <tuple>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/fiber/bcsdf_sample.h>
#include <loom/fiber/check_parameter.h>
#include <loom/fiber/fiber_frame.h>
#include <loom/fiber/lobes.h>
#include <loom/fiber/outgoing_direction.h>
#include <loom/fiber/parameters.h>
#include <loom/math/fresnel.h>
#include <loom/math/sampling.h>
#include <loom/math/spectrum.h>

namespace loom::fiber {

/// Physical parameters of a Chiang fiber. Angles in degrees; sigma_a per unit fiber
/// radius.
template <typename T, int N>
struct ChiangParams {
    using Scalar = T;
    T eta = T(1.55);               ///< index of refraction of the fiber
    Spectrum<T, N> sigma_a{T(0)};  ///< absorption coefficient, per unit radius
    T beta_m = T(0.3);             ///< longitudinal roughness in [0.01, 1]
    T beta_n = T(0.3);             ///< azimuthal roughness in [0.01, 1]
    T alpha = T(2);                ///< cuticle scale tilt, degrees
};

/// \brief Visits the fiber's parameters as \p f(ParamInfo, value) (parameters.h): eta
/// (fixed), sigma_a per channel, beta_m, beta_n, alpha. The bounds are ChiangBcsdf's
/// ranges, sigma_a's cut to the thread's (for_each_param of ThreadParams) and the tilt's
/// to +-10 degrees (hair's cuticle scales tilt 2-4 degrees; the model accepts +-45).
template <typename T, int N, typename F>
constexpr void for_each_param(ChiangParams<T, N>& c, F&& f) {
    f(ParamInfo{"eta", 1.0001, 4, 0.05, ParamFlags::Fixed}, c.eta);
    for (int i = 0; i < N; ++i) f(ParamInfo{sigma_a_name<N>(i), 0, 30}, c.sigma_a[i]);
    f(ParamInfo{"beta_m", 0.01, 1}, c.beta_m);
    f(ParamInfo{"beta_n", 0.01, 1}, c.beta_n);
    f(ParamInfo{"alpha", -10, 10}, c.alpha);
}

/// The same fiber in another scalar type.
template <typename U, typename T, int N>
ChiangParams<U, N> cast_params(const ChiangParams<T, N>& c) {
    ChiangParams<U, N> u;
    u.eta = U(c.eta);
    for (int i = 0; i < N; ++i) u.sigma_a[i] = U(c.sigma_a[i]);
    u.beta_m = U(c.beta_m);
    u.beta_n = U(c.beta_n);
    u.alpha = U(c.alpha);
    return u;
}

/// \brief The hair/fiber BCSDF of Chiang, Bitterli, Tappan and Burley 2016 ("A Practical
/// and Controllable Hair and Fur Model for Production Path Tracing", CGF 35(2)), with the
/// energy-conserving longitudinal term of d'Eon et al. 2011. It is the single-fiber model
/// on which the thread BCSDF of Xia et al. (supplement eq. 2-3) is built.
///
/// Lobes p = 0 (R), 1 (TT), 2 (TRT) and a residual p = 3 for all higher orders:
///   S = sum_{p<3} M_p(v_p; theta_i, theta_o') A_p N_p(dphi) + M_3 A_3 / (2 pi),
/// with M_p the d'Eon term on the scale-tilted outgoing angle, N_p a trimmed logistic
/// around Phi(p) = 2 p gamma_t - 2 gamma_o + p pi, and attenuation A_0 = f,
/// A_1 = (1-f)^2 T, A_2 = A_1 T f, A_3 = A_2 f T / (1 - T f), where f is the unpolarised
/// Fresnel reflectance at the true 3D incidence angle (cos = cos theta_o cos gamma_o),
/// gamma_t follows from the Bravais index eta' = sqrt(eta^2 - sin^2 theta_o) / cos
/// theta_o, and T = exp(-sigma_a 2 cos gamma_t / cos theta_t) is the transmittance of one
/// chord of a unit-radius fiber. Roughness maps: v_0 = v(beta_m), v_1 = v_0/4, v_2 = v_3
/// = 4 v_0; s = s(beta_n) (lobes.h).
///
/// Directions are local to the fiber (fiber_frame.h: x along the tangent) and point away
/// from the fiber; h in [-1, 1] is the offset across it. The model is evaluated
/// non-integrated, h coming from the hit as in Chiang's near-field use.
///
/// Templated on the scalar \p T (float, double, Dual<N> for exact parameter gradients)
/// and the number of channels \p N (1 or 3).
template <typename T, int N = 3>
class ChiangBcsdf {
public:
    static constexpr std::string_view name =
        "hair";  ///< its scene-XML plugin (Mitsuba's)
    using Spec = Spectrum<T, N>;
    static constexpr int p_max = 3;
    using Attenuation = std::array<Spec, p_max + 1>;

    /// Validates every parameter; throws loom::Error naming the first one out of range.
    explicit ChiangBcsdf(const ChiangParams<T, N>& params) : m_params(validated(params)) {
        const T v = longitudinal_variance(params.beta_m);
        m_longitudinal = {LongitudinalLobe<T>(v), LongitudinalLobe<T>(v / T(4)),
                          LongitudinalLobe<T>(v * T(4)), LongitudinalLobe<T>(v * T(4))};
        std::tie(m_sin_2k_alpha, m_cos_2k_alpha) =
            scale_tilt_terms(radians(params.alpha));
    }

    const ChiangParams<T, N>& params() const { return m_params; }

    /// \brief The projected BCSDF S(wo, wi): radiance scattered towards wo per unit
    /// irradiance from wi per unit solid angle, with every cosine factor included. An
    /// integrator multiplies incident radiance by it directly (no extra cosine).
    ///
    /// \param h  Offset across the fiber, in [-1, 1].
    /// \param wo, wi Unit directions in the fiber frame, pointing away from the fiber.
    Spec eval(T h, const Vec3<T>& wo, const Vec3<T>& wi) const {
        Outgoing o = outgoing(h, wo);
        return weighted_sum(o.ap, lobe_terms(o, wi));
    }

    /// \brief Samples wi given wo: a lobe p with probability proportional to the channel
    /// average of A_p, then theta_i from M_p and dphi from N_p (pbrt-v4's scheme).
    ///
    /// \param uc Uniform in [0, 1): chooses the lobe, then (rescaled) the azimuth.
    /// \param u  Uniform in [0, 1)^2: the longitudinal angle.
    /// \return The sample, or nullopt if no lobe carries energy.
    std::optional<BcsdfSample<T, N>> sample(T h, const Vec3<T>& wo, T uc,
                                            Point2<T> u) const {
        Outgoing o = outgoing(h, wo);
        std::array<T, p_max + 1> lobe_pdf = lobe_selection(o.ap);
        // One uniform number picks the lobe, then (rescaled) the azimuth.
        int p = sample_discrete(std::span<const T>(lobe_pdf), uc, nullptr, &uc);
        if (p < 0) return std::nullopt;

        auto [sin_theta_op, cos_theta_op] = tilted_outgoing(
            p, o.dir.sin_theta, o.dir.cos_theta, m_sin_2k_alpha, m_cos_2k_alpha);
        T sin_theta_i =
            m_longitudinal[p].sample_sin_theta_i(u.x, u.y, sin_theta_op, cos_theta_op);
        T cos_theta_i = safe_sqrt(T(1) - sqr(sin_theta_i));

        T dphi = p < p_max
                     ? lobe_deflection(p, o.gamma_o, o.gamma_t) + m_azimuthal.sample(uc)
                     : T(2 * Pi) * uc;
        Vec3<T> wi = o.dir.incident(sin_theta_i, cos_theta_i, dphi);
        LobeTerms mn = lobe_terms(o, sin_theta_i, cos_theta_i, dphi);
        return BcsdfSample<T, N>{weighted_sum(o.ap, mn), wi, weighted_sum(lobe_pdf, mn),
                                 p};
    }

    /// \brief Density per unit solid angle with which sample() returns \p wi.
    T pdf(T h, const Vec3<T>& wo, const Vec3<T>& wi) const {
        Outgoing o = outgoing(h, wo);
        return weighted_sum(lobe_selection(o.ap), lobe_terms(o, wi));
    }

    /// The attenuations A_0..A_3 for (h, wo): the energy each lobe carries.
    Attenuation attenuation(T h, const Vec3<T>& wo) const { return outgoing(h, wo).ap; }

private:
    /// Everything that depends on (h, wo) only, shared by eval, sample and pdf.
    struct Outgoing {
        OutgoingDirection<T> dir;
        T gamma_o, gamma_t;
        Attenuation ap;
    };

    static const ChiangParams<T, N>& validated(const ChiangParams<T, N>& params) {
        check_range("eta", params.eta, 1.0001, 4.0);
        check_range("beta_m", params.beta_m, 0.01, 1.0);
        check_range("beta_n", params.beta_n, 0.01, 1.0);
        check_range("alpha", params.alpha, -45.0, 45.0);
        for (int i = 0; i < N; ++i) check_range("sigma_a", params.sigma_a[i], 0.0, 1e6);
        return params;
    }

    static void check_range(const char* parameter, const T& x, double lo, double hi) {
        check_parameter(parameter, x, lo, hi, "chiang fiber");
    }

    Outgoing outgoing(T h, const Vec3<T>& wo) const {
        using std::exp;
        LOOM_DCHECK(value_of(h) >= -1.0001 && value_of(h) <= 1.0001);
        h = clamp(h, -1, 1);
        Outgoing o{OutgoingDirection<T>(wo), T(0), T(0), {}};
        const T eta = m_params.eta;
        Chord<T> chord = single_chord(h, o.dir.sin_theta, o.dir.cos_theta, eta);
        o.gamma_o = chord.gamma_o;
        o.gamma_t = chord.gamma_t;
        Spec transmittance = exp(m_params.sigma_a * T(-chord.length));

        // Attenuation: Fresnel at the true 3D incidence angle with the real eta.
        T cos_gamma_o = safe_sqrt(T(1) - sqr(h));
        T f = fresnel_dielectric(T(o.dir.cos_theta * cos_gamma_o), eta);
        o.ap[0] = Spec(f);
        o.ap[1] = transmittance * sqr(T(1) - f);
        o.ap[2] = o.ap[1] * transmittance * f;
        Spec tf = transmittance * f;
        for (int i = 0; i < N; ++i) {
            T denom = T(1) - tf[i];
            o.ap[3][i] = value_of(denom) > 0 ? T(o.ap[2][i] * tf[i] / denom) : T(0);
        }
        return o;
    }

    /// The products M_p N_p of every lobe at wi; eval weights them by A_p, pdf by the
    /// lobe probabilities.
    using LobeTerms = std::array<T, p_max + 1>;
    LobeTerms lobe_terms(const Outgoing& o, const Vec3<T>& wi) const {
        T sin_theta_i = clamp(wi.x, -1, 1);
        T dphi = o.dir.relative_azimuth(wi);
        return lobe_terms(o, sin_theta_i, safe_sqrt(T(1) - sqr(sin_theta_i)), dphi);
    }
    LobeTerms lobe_terms(const Outgoing& o, const T& sin_theta_i, const T& cos_theta_i,
                         const T& dphi) const {
        LobeTerms mn;
        for (int p = 0; p < p_max; ++p) {
            auto [sin_theta_op, cos_theta_op] = tilted_outgoing(
                p, o.dir.sin_theta, o.dir.cos_theta, m_sin_2k_alpha, m_cos_2k_alpha);
            mn[p] = m_longitudinal[p].eval(cos_theta_i, cos_theta_op, sin_theta_i,
                                           sin_theta_op)
                    * azimuthal_scattering(dphi, p, m_azimuthal, o.gamma_o, o.gamma_t);
        }
        mn[p_max] = m_longitudinal[p_max].eval(cos_theta_i, o.dir.cos_theta, sin_theta_i,
                                               o.dir.sin_theta)
                    * T(Inv2Pi);
        return mn;
    }

    template <typename W>
    static W weighted_sum(const std::array<W, p_max + 1>& weights, const LobeTerms& mn) {
        W sum = weights[0] * mn[0];
        for (int p = 1; p <= p_max; ++p) sum += weights[p] * mn[p];
        return sum;
    }

    ChiangParams<T, N> m_params;
    std::array<LongitudinalLobe<T>, p_max + 1> m_longitudinal;
    TrimmedLogistic<T> m_azimuthal{T(azimuthal_scale(m_params.beta_n))};
    std::array<T, 3> m_sin_2k_alpha, m_cos_2k_alpha;
};

template <typename T, int N>
struct ModelOf<ChiangParams<T, N>> {
    using type = ChiangBcsdf<T, N>;
};

/// \brief sigma_a (per unit radius) of a fiber with eumelanin and pheomelanin
/// concentrations \p eumelanin, \p pheomelanin (pbrt-v3's fit to d'Eon et al. 2011).
template <typename T>
Spectrum<T, 3> sigma_a_from_melanin(T eumelanin, T pheomelanin) {
    require(eumelanin >= 0 && pheomelanin >= 0 && std::isfinite(double(eumelanin))
                && std::isfinite(double(pheomelanin)),
            "melanin concentrations must be finite and >= 0", "chiang fiber");
    return Spectrum<T, 3>(T(0.419), T(0.697), T(1.37)) * eumelanin
           + Spectrum<T, 3>(T(0.187), T(0.4), T(1.05)) * pheomelanin;
}

/// \brief sigma_a (per unit radius) that gives a fiber assembly of multiple-scattering
/// albedo \p color at azimuthal roughness \p beta_n (Chiang et al. 2016, eq. 9 of
/// sec. 4.2). Each channel of \p color must lie in (0, 1].
template <typename T>
Spectrum<T, 3> sigma_a_from_color(const Spectrum<T, 3>& color, T beta_n) {
    using std::log, std::pow;
    Spectrum<T, 3> sigma_a;
    T denom = T(5.969) - T(0.215) * beta_n + T(2.532) * sqr(beta_n)
              - T(10.73) * pow(beta_n, 3) + T(5.574) * pow(beta_n, 4)
              + T(0.245) * pow(beta_n, 5);
    for (int i = 0; i < 3; ++i) {
        require(color[i] > 0 && color[i] <= 1,
                fmt::format("colour channel {} = {} is outside (0, 1]", i, color[i]),
                "chiang fiber");
        sigma_a[i] = sqr(log(color[i]) / denom);
    }
    return sigma_a;
}

}  // namespace loom::fiber
