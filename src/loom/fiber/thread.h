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
#include <loom/math/sampling.h>
#include <loom/math/spectrum.h>

namespace loom::fiber {

/// How the lobe scale factors lambda_p depend on the longitudinal angle.
enum class ScaleForm {
    Constant,  ///< lambda_p fixed: the per-angle fits of the supplement (Fig. 7, Fig. 8
               ///< top)
    Eq5,       ///< lambda_p(cos theta) of the supplement's eq. 5 (Fig. 8 bottom)
};

/// \brief The scale factors lambda_0..2 of the thread BCSDF (Xia et al. supplement, eq.
/// 5):
///   lambda_0 = r0a cos^2 + r0b cos + r0c,  lambda_1 = r1a cos,
///   lambda_2 = 1 / (r2a cos + r2b) + r2c,
/// or three constants. Negative values (eq. 5 extrapolated) are clamped to 0.
template <typename T>
struct ScaleFactors {
    ScaleForm form = ScaleForm::Constant;
    std::array<T, 3> lambda{T(0.2), T(0.6), T(0.2)};  ///< Constant form
    T r0a = T(0), r0b = T(0), r0c = T(0.2);           ///< Eq5 form, lambda_0
    T r1a = T(0.6);                                   ///< Eq5 form, lambda_1
    T r2a = T(0), r2b = T(5), r2c = T(0);             ///< Eq5 form, lambda_2

    std::array<T, 3> operator()(const T& cos_theta) const {
        std::array<T, 3> l = lambda;
        if (form == ScaleForm::Eq5) {
            l[0] = (r0a * cos_theta + r0b) * cos_theta + r0c;
            l[1] = r1a * cos_theta;
            l[2] = T(1) / (r2a * cos_theta + r2b) + r2c;
        }
        for (T& x : l)
            if (!(value_of(x) > 0)) x = T(0);
        return l;
    }
};

/// Parameters of a thread BCSDF (ThreadBcsdf). Lengths in units of the thread radius,
/// angles in degrees.
template <typename T, int N>
struct ThreadParams {
    using Scalar = T;
    T eta = T(1.55);               ///< fiber index: places the lobes and the chord
    Spectrum<T, N> sigma_a{T(0)};  ///< effective absorption, per unit thread radius
    std::array<T, 3> beta_m{T(0.3), T(0.3), T(0.3)};  ///< alpha_p: longitudinal roughness
    std::array<T, 3> beta_n{T(0.3), T(0.3), T(0.3)};  ///< beta_p: azimuthal roughness
    /// Cuticle-scale tilt (Chiang's alpha) in degrees: 0 is the supplement's eq. 4.
    T tilt = T(0);
    ScaleFactors<T> scale;
};

/// \brief Visits the thread's parameters as \p f(ParamInfo, value) (parameters.h): eta
/// (fixed), sigma_a per channel, alpha_0..2, beta_0..2, tilt, then the scale factors of
/// the form \p t holds: lambda_0..2 (1 and 2 attenuated) or eq. 5's r0a r0b r0c r1a r2a
/// r2b r2c. The bounds are the box the inversion searches, inside what ThreadBcsdf
/// accepts.
template <typename T, int N, typename F>
constexpr void for_each_param(ThreadParams<T, N>& t, F&& f) {
    constexpr std::string_view alpha[3] = {"alpha_0", "alpha_1", "alpha_2"};
    constexpr std::string_view beta[3] = {"beta_0", "beta_1", "beta_2"};
    constexpr std::string_view lambda[3] = {"lambda_0", "lambda_1", "lambda_2"};
    f(ParamInfo{"eta", 1.0001, 4, 0.05, ParamFlags::Fixed}, t.eta);
    for (int i = 0; i < N; ++i) f(ParamInfo{sigma_a_name<N>(i), 0, 30}, t.sigma_a[i]);
    for (std::size_t p = 0; p < 3; ++p) f(ParamInfo{alpha[p], 0.01, 1}, t.beta_m[p]);
    for (std::size_t p = 0; p < 3; ++p) f(ParamInfo{beta[p], 0.01, 1}, t.beta_n[p]);
    f(ParamInfo{"tilt", -10, 10}, t.tilt);
    ScaleFactors<T>& s = t.scale;
    if (s.form == ScaleForm::Constant) {
        for (std::size_t p = 0; p < 3; ++p)
            f(ParamInfo{lambda[p], 0, 1, 0.05,
                        p == 0 ? ParamFlags::None : ParamFlags::Attenuated},
              s.lambda[p]);
        return;
    }
    // Bounds that keep r2a cos + r2b >= 0.1 for every cos in [0, 1].
    f(ParamInfo{"r0a", -2, 2, 0.02}, s.r0a);
    f(ParamInfo{"r0b", -2, 2, 0.02}, s.r0b);
    f(ParamInfo{"r0c", -1, 1, 0.02}, s.r0c);
    f(ParamInfo{"r1a", 0, 2}, s.r1a);
    f(ParamInfo{"r2a", -0.9, 100}, s.r2a);
    f(ParamInfo{"r2b", 1, 100}, s.r2b);
    f(ParamInfo{"r2c", -1, 1, 0.02}, s.r2c);
}

/// The same thread in another scalar type (the fits run in double, renderers in Float).
template <typename U, typename T, int N>
ThreadParams<U, N> cast_params(const ThreadParams<T, N>& t) {
    ThreadParams<U, N> u;
    u.eta = U(t.eta);
    for (int i = 0; i < N; ++i) u.sigma_a[i] = U(t.sigma_a[i]);
    for (int p = 0; p < 3; ++p) {
        u.beta_m[p] = U(t.beta_m[p]);
        u.beta_n[p] = U(t.beta_n[p]);
        u.scale.lambda[p] = U(t.scale.lambda[p]);
    }
    u.tilt = U(t.tilt);
    u.scale.form = t.scale.form;
    u.scale.r0a = U(t.scale.r0a), u.scale.r0b = U(t.scale.r0b),
    u.scale.r0c = U(t.scale.r0c);
    u.scale.r1a = U(t.scale.r1a);
    u.scale.r2a = U(t.scale.r2a), u.scale.r2b = U(t.scale.r2b),
    u.scale.r2c = U(t.scale.r2c);
    return u;
}

/// \brief The thread BCSDF S_t of Xia et al. (supplement eq. 4): three lobes, each a
/// single fiber's R, TT or TRT lobe independently scaled and widened, that stand for the
/// scattering of a whole bundle of fibers.
///
///   S_t = sum_{p=0..2} M_tp(alpha_p; theta_i, theta_o) N_tp(beta_p; dphi) A_tp,
///   A_t0 = lambda_0(theta),  A_t1 = lambda_1(theta) T_r,  A_t2 = lambda_2(theta) T_r,
///
/// M_tp is d'Eon's longitudinal term with variance v(alpha_p) (Chiang's eq. 7 map) on the
/// outgoing angle rotated by the cuticle-scale tilt exactly as ChiangBcsdf does it
/// (Chiang et al. 2016, sec. 4; pbrt-v4's form, lobes.h tilted_outgoing: theta_o - 2 tilt
/// for R, + tilt for TT, + 4 tilt for TRT); tilt 0 is eq. 4 itself, bit for bit. N_tp is
/// a trimmed logistic of scale s(beta_p) (Chiang's eq. 8 map) around the single-fiber
/// deflection Phi(p, gamma_o, gamma_t), gamma_t from the Bravais index of \c eta; T_r =
/// exp(-sigma_a l) with l = 2 cos gamma_t / cos theta_t the chord of the thread's circle,
/// in thread radii. lambda_p comes from ScaleFactors at cos theta_o: on the specular cone
/// (|theta_o| = |theta_i|, where M concentrates) that is the supplement's
/// lambda_p(theta_i), and it keeps the lobe choice a function of wo alone.
///
/// Energy guard: if lambda_0 + (lambda_1 + lambda_2) max_h T_r exceeds 1 (eq. 5 pushed
/// past the angles it was fitted on), every A_tp is scaled down so the directional albedo
/// is at most 1. It depends on the attenuations alone: the tilt rotates each M_tp, which
/// stays a density in theta_i, so the guard holds at any tilt. Fits never reach the
/// guard: they use azimuthal_curve (fit/).
///
/// Evaluated non-integrated (h from the hit) like ChiangBcsdf, with the same frame
/// (fiber_frame.h) and the same meaning of eval() (projected BCSDF, cosines included).
/// Sampling picks lobe p with probability A_tp / sum A_tq (channel averages), then
/// theta_i from M_tp (about the tilted angle) and dphi from N_tp.
template <typename T, int N = 3>
class ThreadBcsdf {
public:
    static constexpr std::string_view name = "thread";  ///< its scene-XML plugin
    using Spec = Spectrum<T, N>;
    static constexpr int lobes = 3;
    using Attenuation = std::array<Spec, lobes>;

    /// Validates every parameter; throws loom::Error naming the first one out of range.
    explicit ThreadBcsdf(const ThreadParams<T, N>& params) : m_params(validated(params)) {
        for (int p = 0; p < lobes; ++p) {
            m_longitudinal[p] =
                LongitudinalLobe<T>(longitudinal_variance(params.beta_m[p]));
            m_azimuthal[p] = TrimmedLogistic<T>(azimuthal_scale(params.beta_n[p]));
        }
        std::tie(m_sin_2k_tilt, m_cos_2k_tilt) = scale_tilt_terms(radians(params.tilt));
    }

    const ThreadParams<T, N>& params() const { return m_params; }

    /// The projected BCSDF (see ChiangBcsdf::eval).
    Spec eval(T h, const Vec3<T>& wo, const Vec3<T>& wi) const {
        Outgoing o = outgoing(h, wo);
        LobeTerms mn = lobe_terms(o, wi);
        Spec sum = o.ap[0] * mn[0];
        for (int p = 1; p < lobes; ++p) sum += o.ap[p] * mn[p];
        return sum;
    }

    /// \brief Samples wi given wo (see ChiangBcsdf::sample for the arguments).
    std::optional<BcsdfSample<T, N>> sample(T h, const Vec3<T>& wo, T uc,
                                            Point2<T> u) const {
        Outgoing o = outgoing(h, wo);
        std::array<T, lobes> lobe_pdf = lobe_selection(o.ap);
        int p = sample_discrete(std::span<const T>(lobe_pdf), uc, nullptr, &uc);
        if (p < 0) return std::nullopt;

        auto [sin_theta_op, cos_theta_op] = tilted_outgoing(
            p, o.dir.sin_theta, o.dir.cos_theta, m_sin_2k_tilt, m_cos_2k_tilt);
        T sin_theta_i =
            m_longitudinal[p].sample_sin_theta_i(u.x, u.y, sin_theta_op, cos_theta_op);
        T cos_theta_i = safe_sqrt(T(1) - sqr(sin_theta_i));
        T dphi = lobe_deflection(p, o.chord.gamma_o, o.chord.gamma_t)
                 + m_azimuthal[p].sample(uc);
        Vec3<T> wi = o.dir.incident(sin_theta_i, cos_theta_i, dphi);
        LobeTerms mn = lobe_terms(o, sin_theta_i, cos_theta_i, dphi);
        Spec value = o.ap[0] * mn[0];
        T pdf = lobe_pdf[0] * mn[0];
        for (int q = 1; q < lobes; ++q) {
            value += o.ap[q] * mn[q];
            pdf += lobe_pdf[q] * mn[q];
        }
        return BcsdfSample<T, N>{value, wi, pdf, p};
    }

    /// Density per unit solid angle with which sample() returns \p wi.
    T pdf(T h, const Vec3<T>& wo, const Vec3<T>& wi) const {
        Outgoing o = outgoing(h, wo);
        std::array<T, lobes> lobe_pdf = lobe_selection(o.ap);
        LobeTerms mn = lobe_terms(o, wi);
        T sum = lobe_pdf[0] * mn[0];
        for (int p = 1; p < lobes; ++p) sum += lobe_pdf[p] * mn[p];
        return sum;
    }

    /// The attenuations A_t0..A_t2 for (h, wo): the energy each lobe carries.
    Attenuation attenuation(T h, const Vec3<T>& wo) const { return outgoing(h, wo).ap; }

private:
    struct Outgoing {
        OutgoingDirection<T> dir;
        Chord<T> chord;
        Attenuation ap;
    };
    using LobeTerms = std::array<T, lobes>;

    static const ThreadParams<T, N>& validated(const ThreadParams<T, N>& params) {
        check_range("eta", params.eta, 1.0001, 4.0);
        for (int i = 0; i < N; ++i) check_range("sigma_a", params.sigma_a[i], 0.0, 1e6);
        for (int p = 0; p < lobes; ++p) {
            check_range(fmt::format("alpha_{}", p), params.beta_m[p], 0.01, 1.0);
            check_range(fmt::format("beta_{}", p), params.beta_n[p], 0.01, 1.0);
        }
        check_range("tilt", params.tilt, -45.0, 45.0);
        const ScaleFactors<T>& s = params.scale;
        if (s.form == ScaleForm::Constant) {
            for (int p = 0; p < lobes; ++p)
                check_range(fmt::format("lambda_{}", p), s.lambda[p], 0.0, 1e3);
        } else {
            for (auto [parameter, x] : {std::pair{"r0a", s.r0a},
                                        {"r0b", s.r0b},
                                        {"r0c", s.r0c},
                                        {"r1a", s.r1a},
                                        {"r2a", s.r2a},
                                        {"r2c", s.r2c}})
                check_range(parameter, x, -1e3, 1e3);
            // r2a cos + r2b must stay positive for every cos in [0, 1].
            check_range("r2b", s.r2b, 1e-6, 1e3);
            check_range("r2a + r2b", T(s.r2a + s.r2b), 1e-6, 2e3);
        }
        return params;
    }

    static void check_range(const std::string& parameter, const T& x, double lo,
                            double hi) {
        check_parameter(parameter, x, lo, hi, "thread bcsdf");
    }

    Outgoing outgoing(T h, const Vec3<T>& wo) const {
        using std::exp;
        LOOM_DCHECK(value_of(h) >= -1.0001 && value_of(h) <= 1.0001);
        h = clamp(h, -1, 1);
        Outgoing o{OutgoingDirection<T>(wo), {}, {}};
        o.chord = single_chord(h, o.dir.sin_theta, o.dir.cos_theta, m_params.eta);

        std::array<T, lobes> lambda = m_params.scale(o.dir.cos_theta);
        Spec transmittance = exp(m_params.sigma_a * T(-o.chord.length));
        T guard = energy_guard(lambda, o.dir.sin_theta, o.dir.cos_theta);
        o.ap[0] = Spec(T(lambda[0] * guard));
        o.ap[1] = transmittance * T(lambda[1] * guard);
        o.ap[2] = transmittance * T(lambda[2] * guard);
        return o;
    }

    /// min(1, 1 / max over h and channels of sum_p A_tp): T_r is largest at the shortest
    /// chord, h = +-1.
    T energy_guard(const std::array<T, lobes>& lambda, const T& sin_theta_o,
                   const T& cos_theta_o) const {
        using std::exp;
        T shortest = single_chord(T(1), sin_theta_o, cos_theta_o, m_params.eta).length;
        T max_albedo = T(0);
        for (int i = 0; i < N; ++i) {
            T albedo =
                lambda[0]
                + (lambda[1] + lambda[2]) * exp(T(-m_params.sigma_a[i] * shortest));
            if (value_of(albedo) > value_of(max_albedo)) max_albedo = albedo;
        }
        return value_of(max_albedo) > 1 ? T(T(1) / max_albedo) : T(1);
    }

    LobeTerms lobe_terms(const Outgoing& o, const Vec3<T>& wi) const {
        T sin_theta_i = clamp(wi.x, -1, 1);
        T dphi = o.dir.relative_azimuth(wi);
        return lobe_terms(o, sin_theta_i, safe_sqrt(T(1) - sqr(sin_theta_i)), dphi);
    }
    LobeTerms lobe_terms(const Outgoing& o, const T& sin_theta_i, const T& cos_theta_i,
                         const T& dphi) const {
        LobeTerms mn;
        for (int p = 0; p < lobes; ++p) {
            auto [sin_theta_op, cos_theta_op] = tilted_outgoing(
                p, o.dir.sin_theta, o.dir.cos_theta, m_sin_2k_tilt, m_cos_2k_tilt);
            mn[p] = m_longitudinal[p].eval(cos_theta_i, cos_theta_op, sin_theta_i,
                                           sin_theta_op)
                    * azimuthal_scattering(dphi, p, m_azimuthal[p], o.chord.gamma_o,
                                           o.chord.gamma_t);
        }
        return mn;
    }

    ThreadParams<T, N> m_params;
    std::array<LongitudinalLobe<T>, lobes> m_longitudinal;
    std::array<TrimmedLogistic<T>, lobes> m_azimuthal{
        TrimmedLogistic<T>(T(1)), TrimmedLogistic<T>(T(1)), TrimmedLogistic<T>(T(1))};
    std::array<T, 3> m_sin_2k_tilt, m_cos_2k_tilt;  ///< of tilt, 2 tilt, 4 tilt
};

template <typename T, int N>
struct ModelOf<ThreadParams<T, N>> {
    using type = ThreadBcsdf<T, N>;
};

}  // namespace loom::fiber
