#include <Eigen/Dense>
#include <cmath>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/core/parallel.h>
#include <loom/fit/adam.h>
#include <loom/fit/levenberg_marquardt.h>
#include <loom/fit/parameters.h>
#include <loom/inverse/invert.h>
#include <loom/inverse/replay.h>
#include <loom/math/autodiff.h>

namespace loom::inverse {

namespace {

/// The number of inverted parameters for a scale-factor form (parameter_names()).
constexpr int parameter_count(fiber::ScaleForm form) {
    fiber::ThreadParams<double, 3> t;
    t.scale.form = form;
    return fiber::free_parameter_count(t);
}

/// \brief e^{2 mean(sigma_a)}: photos determine the transmitted lobes' lambda_p
/// e^{-sigma_a l} with a chord l near 2 much better than either factor (the two trade off
/// along a long, shallow valley). Moving lambda_p / transmitted_scale instead turns that
/// valley into (nearly) the sigma_a axes, which Adam's per-coordinate steps follow fast.
template <typename T>
T transmitted_scale(const Spectrum<T, 3>& sigma_a) {
    using std::exp;
    return exp(T(2.0 / 3.0) * (sigma_a[0] + sigma_a[1] + sigma_a[2]));
}

/// \brief The inverted parameters of \p params: the model's free parameters (fiber
/// parameters.h) with their bounds, the attenuated ones moved divided by
/// transmitted_scale, what the photos determine best.
template <typename P>
std::vector<fit::ParameterSpec> parameter_specs(P params) {
    const double transmitted = transmitted_scale(params.sigma_a);
    std::vector<fit::ParameterSpec> specs;
    fiber::for_each_free_param(params, [&](const fiber::ParamInfo& p, double x) {
        if (fiber::has_flag(p.flags, fiber::ParamFlags::Attenuated)) x /= transmitted;
        specs.push_back({std::string(p.name), x, p.lo, p.hi, p.rate});
    });
    return specs;
}

/// \p t with scale factors of \p form: eq. 5's coefficients start out as the constant
/// lambdas (lambda_2 = 1 / r2b), constants as eq. 5 at normal incidence.
fiber::ThreadParams<double, 3> with_scale_form(fiber::ThreadParams<double, 3> t,
                                               fiber::ScaleForm form) {
    fiber::ScaleFactors<double>& f = t.scale;
    if (f.form == form) return t;
    if (form == fiber::ScaleForm::Eq5) {
        f.r0a = f.r0b = f.r2a = f.r2c = 0;
        f.r0c = f.lambda[0];
        f.r1a = f.lambda[1];
        f.r2b = 1 / std::max(f.lambda[2], 0.01);
    } else {
        f.lambda = f(1.0);
    }
    f.form = form;
    return t;
}

/// \brief The parameters at unconstrained \p u, as scalars of type T (Dual: d / du):
/// \p base with its free parameters replaced (parameter_specs()'s inverse).
template <typename T, typename P>
auto params_at(const std::vector<fit::ParameterSpec>& specs, const std::vector<T>& u,
               const P& base) {
    auto params = fiber::cast_params<T>(base);
    std::vector<T> x;
    for (std::size_t i = 0; i < specs.size(); ++i)
        x.push_back(fit::from_unconstrained(specs[i], u[i]));
    fiber::unpack(params, std::span<const T>(x));
    const T transmitted = transmitted_scale(params.sigma_a);
    fiber::for_each_free_param(params, [&](const fiber::ParamInfo& p, T& value) {
        if (fiber::has_flag(p.flags, fiber::ParamFlags::Attenuated))
            value = value * transmitted;
    });
    return params;
}

/// A photo box-filtered to the replay's resolution, with its mask (1 where it counts).
struct Target {
    ReplayImage replay;
    std::vector<RGB> pixels;
    std::vector<float> mask;
    double norm = 0;  ///< sum_masked |photo|^2
};

template <typename P>
Target make_target(const Capture& capture, const Photo& photo, const P& proposal,
                   const InvertStage& stage, int vertices, std::uint64_t seed) {
    const int w = photo.image.width, h = photo.image.height;
    int d = 1;
    for (int k = 2; stage.size > 0 && std::max(w, h) / k >= stage.size; ++k)
        if (w % k == 0 && h % k == 0) d = k;
    require(photo.camera.width == w && photo.camera.height == h,
            fmt::format("photo '{}': the camera's film is {}x{}, the image {}x{}",
                        photo.name, photo.camera.width, photo.camera.height, w, h),
            "invert");
    Target t;
    t.replay = record_photo(capture, photo, proposal, {stage.spp, seed, d, vertices});
    const int rw = t.replay.width, rh = t.replay.height;
    t.pixels.assign(std::size_t(rw) * std::size_t(rh), RGB(0));
    t.mask.assign(t.pixels.size(), 0.0f);
    for (int y = 0; y < rh; ++y)
        for (int x = 0; x < rw; ++x) {
            RGB sum(0);
            float m = 0;
            for (int j = 0; j < d; ++j)
                for (int i = 0; i < d; ++i) {
                    const auto& p = photo.image(x * d + i, y * d + j);
                    sum += RGB(p[0], p[1], p[2]);
                    m += photo.mask ? (
                             (*photo.mask)(x * d + i, y * d + j)[0] > 0.5f ? 1.0f : 0.0f)
                                    : 1.0f;
                }
            const std::size_t k = std::size_t(y) * std::size_t(rw) + std::size_t(x);
            t.pixels[k] = sum / float(d * d);
            t.mask[k] = m / float(d * d) > 0.5f ? 1.0f : 0.0f;
            for (int c = 0; c < 3; ++c) t.norm += t.mask[k] * sqr(double(t.pixels[k][c]));
        }
    require(t.norm > 0,
            fmt::format("photo '{}' is black where its mask counts", photo.name),
            "invert");
    return t;
}

/// The relative L2 loss of the render of \p params against the photo of \p t.
template <typename P>
typename P::Scalar target_loss(const Target& t, const P& params) {
    using T = typename P::Scalar;
    const std::vector<Spectrum<T, 3>> img =
        replay(t.replay, fiber::model_of_t<P>(params));
    T sum(0);
    for (std::size_t i = 0; i < img.size(); ++i) {
        if (t.mask[i] == 0) continue;
        for (int c = 0; c < 3; ++c) {
            const T e = img[i][c] - T(t.pixels[i][c]);
            sum += e * e;
        }
    }
    return sum / T(t.norm);
}

/// The Gauss-Newton normal equations of target_loss() in the N unconstrained variables
/// (the Dual derivatives of \p params): residuals (render - photo) / sqrt(norm).
template <int N, typename P>
fit::NormalEquations target_normal_equations(const Target& t, const P& params) {
    const std::vector<Spectrum<Dual<N>, 3>> img =
        replay(t.replay, fiber::model_of_t<P>(params));
    Eigen::Matrix<double, N, N> jtj = Eigen::Matrix<double, N, N>::Zero();
    Eigen::Vector<double, N> jtr = Eigen::Vector<double, N>::Zero();
    double loss = 0;
    const double scale = 1 / std::sqrt(t.norm);
    for (std::size_t i = 0; i < img.size(); ++i) {
        if (t.mask[i] == 0) continue;
        for (int c = 0; c < 3; ++c) {
            const double r = (img[i][c].value() - double(t.pixels[i][c])) * scale;
            Eigen::Vector<double, N> j;
            for (int k = 0; k < N; ++k) j[k] = img[i][c].derivatives()[k] * scale;
            loss += r * r;
            jtr += r * j;
            jtj.noalias() += j * j.transpose();
        }
    }
    return {loss, std::vector<double>(jtj.data(), jtj.data() + N * N),
            std::vector<double>(jtr.data(), jtr.data() + N)};
}

/// The capture's photos recorded for replay, photo i from streams of seed + 977 i.
template <typename P>
std::vector<Target> make_targets(const Capture& capture, const P& proposal,
                                 const InvertStage& stage, int vertices,
                                 std::uint64_t seed) {
    std::vector<Target> targets;
    for (std::size_t i = 0; i < capture.photos.size(); ++i)
        targets.push_back(make_target(capture, capture.photos[i], proposal, stage,
                                      vertices, seed + 977 * i));
    return targets;
}

/// One stage of invert() with N = parameter_count(result.params.scale.form) Dual
/// derivatives; updates \p result.
template <int N>
void run_stage(const std::vector<Target>& targets, const InvertStage& stage, int index,
               const InvertOptions& options, InvertResult& result) {
    using D = Dual<N>;
    const std::vector<fit::ParameterSpec> specs = parameter_specs(result.params);
    std::vector<double> u0, rates;
    for (const fit::ParameterSpec& p : specs) {
        u0.push_back(
            fit::to_unconstrained(p, std::clamp(p.initial, p.lo + 1e-6, p.hi - 1e-6)));
        rates.push_back(p.learning_rate);
    }
    const fiber::ThreadParams<double, 3> base = result.params;
    int iteration = 0;
    bool stopped = false;
    std::vector<double> best_u = u0;
    double best_loss = Infinity;
    // The parameters at u with d/du, and the bookkeeping after each evaluation.
    auto dual_params = [&](std::span<const double> u) {
        std::vector<D> du;
        for (int i = 0; i < N; ++i) du.push_back(make_variable<N>(u[std::size_t(i)], i));
        return params_at(specs, du, base);
    };
    auto evaluated = [&](std::span<const double> u, double loss, bool refinement) {
        result.losses.push_back(loss);
        if (options.progress) {
            const std::vector<double> uv(u.begin(), u.end());
            options.progress(
                {index, iteration, refinement, loss, params_at(specs, uv, base)});
        }
        ++iteration;
    };
    fit::Objective objective = [&](std::span<const double> u, std::span<double> grad) {
        // After a stop request Adam sees a flat objective and ends on its plateau test.
        if (stopped || (options.stop && options.stop->load())) {
            stopped = true;
            std::fill(grad.begin(), grad.end(), 0.0);
            return best_loss;
        }
        const auto p = dual_params(u);
        // The photos in parallel, summed in their order (the same at any thread count).
        std::vector<D> losses(targets.size());
        parallel_for(targets.size(),
                     [&](std::uint64_t i) { losses[i] = target_loss(targets[i], p); });
        D loss(0);
        for (const D& l : losses) loss += l;
        for (int i = 0; i < N; ++i) grad[std::size_t(i)] = loss.derivatives()[i];
        if (loss.value() < best_loss) {
            best_loss = loss.value();
            best_u.assign(u.begin(), u.end());
        }
        evaluated(u, loss.value(), false);
        return loss.value();
    };
    fit::AdamOptions adam;
    adam.max_iterations = stage.iterations;
    adam.patience = 30;
    fit::AdamResult r = fit::minimize_adam(objective, u0, rates, adam);
    if (stopped) r.u = best_u, r.loss = best_loss;
    if (!stopped && stage.refinements > 0) {
        fit::LeastSquares least_squares = [&](std::span<const double> u) {
            const auto p = dual_params(u);
            std::vector<fit::NormalEquations> parts(targets.size());
            parallel_for(targets.size(), [&](std::uint64_t i) {
                parts[i] = target_normal_equations<N>(targets[i], p);
            });
            fit::NormalEquations sum = parts.front();
            for (std::size_t i = 1; i < parts.size(); ++i) {
                sum.loss += parts[i].loss;
                for (std::size_t k = 0; k < sum.jtj.size(); ++k)
                    sum.jtj[k] += parts[i].jtj[k];
                for (std::size_t k = 0; k < sum.jtr.size(); ++k)
                    sum.jtr[k] += parts[i].jtr[k];
            }
            evaluated(u, sum.loss, true);
            return sum;
        };
        fit::LevenbergMarquardtOptions lm;
        lm.max_evaluations = stage.refinements;
        lm.stop = [&] { return options.stop && options.stop->load(); };
        // Starts with an evaluation at r.u: its best is never worse than Adam's.
        const fit::LevenbergMarquardtResult polished =
            fit::minimize_levenberg_marquardt(least_squares, r.u, lm);
        stopped = lm.stop();
        if (polished.loss < r.loss) r.u = polished.u, r.loss = polished.loss;
    }
    result.iterations += iteration;
    result.params = params_at(specs, r.u, base);
    result.loss = r.loss;
    result.complete = !stopped;
}

}  // namespace

std::vector<std::string> parameter_names(fiber::ScaleForm form) {
    return fiber::parameter_names(
        with_scale_form(fiber::ThreadParams<double, 3>{}, form));
}

double capture_loss(const Capture& capture, const fiber::ThreadParams<double, 3>& params,
                    const InvertStage& stage, int vertices, std::uint64_t seed) {
    double loss = 0;
    for (const Target& t : make_targets(capture, params, stage, vertices, seed))
        loss += target_loss(t, params);
    return loss;
}

InvertResult invert(const Capture& capture, const InvertOptions& options) {
    require(!capture.photos.empty(), "the capture has no photos", "invert");
    require(!options.stages.empty(), "no inversion stages", "invert");
    InvertResult result;
    result.params = with_scale_form(options.initial, options.scale);
    for (std::size_t s = 0; s < options.stages.size() && result.complete; ++s) {
        const InvertStage& stage = options.stages[s];
        require(stage.iterations >= 1 && stage.iterations <= 100000,
                "stage iterations must be in [1, 100000]", "invert");
        // Each stage's bounce directions are proposed from its starting parameters.
        const std::vector<Target> targets = make_targets(
            capture, result.params, stage, options.vertices, options.seed + s);
        if (options.scale == fiber::ScaleForm::Constant)
            run_stage<parameter_count(fiber::ScaleForm::Constant)>(targets, stage, int(s),
                                                                   options, result);
        else
            run_stage<parameter_count(fiber::ScaleForm::Eq5)>(targets, stage, int(s),
                                                              options, result);
    }
    return result;
}

}  // namespace loom::inverse
