#include <array>
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include <loom/core/parallel.h>
#include <loom/core/progress.h>
#include <loom/core/rng.h>
#include <loom/fiber/furnace.h>
#include <loom/math/sampling.h>

namespace loom::fiber {

namespace {

constexpr std::uint64_t k_samples_per_unit = 1 << 14;

/// Per-channel sums of the weights and their squares over one unit.
struct Moments {
    std::array<double, 3> sum{}, sum_sq{};
};

}  // namespace

FurnaceResult directional_albedo(const Bcsdf& model, const FurnaceOptions& options) {
    require(std::isfinite(options.theta_o_deg) && std::abs(options.theta_o_deg) < 90,
            fmt::format("theta_o = {} degrees is outside (-90, 90)", options.theta_o_deg),
            "furnace");
    require(options.samples >= 1 && options.samples <= 100'000'000'000ull,
            fmt::format("sample count {} is outside [1, 1e11]", options.samples),
            "furnace");

    const Float theta_o = Float(options.theta_o_deg * Pi / 180);
    const Vec3f wo = direction_from_angles(theta_o, Float(0));
    const std::uint64_t n_units =
        (options.samples + k_samples_per_unit - 1) / k_samples_per_unit;
    std::vector<Moments> units(n_units);
    ProgressBar progress("furnace", n_units);

    parallel_for(n_units, [&](std::uint64_t unit) {
        Rng rng(options.seed, unit);
        const std::uint64_t begin = unit * k_samples_per_unit;
        const std::uint64_t end = std::min(options.samples, begin + k_samples_per_unit);
        Moments m;
        for (std::uint64_t i = begin; i < end; ++i) {
            Float h = Float(2) * rng.uniform_float() - Float(1);
            RGB weight(Float(0));
            if (options.estimator == FurnaceEstimator::Sampled) {
                Float uc = rng.uniform_float();
                Point2f u{rng.uniform_float(), rng.uniform_float()};
                if (auto s = sample(model, h, wo, uc, u); s && s->pdf > 0)
                    weight = s->value / s->pdf;
            } else {
                Point2f u{rng.uniform_float(), rng.uniform_float()};
                Vec3f wi = sample_uniform_sphere(u);
                weight = eval(model, h, wo, wi) / uniform_sphere_pdf<Float>();
            }
            for (int c = 0; c < 3; ++c) {
                m.sum[c] += double(weight[c]);
                m.sum_sq[c] += double(weight[c]) * double(weight[c]);
            }
        }
        units[unit] = m;
        progress.advance();
    });
    progress.finish();

    Moments total;
    for (const Moments& m : units)
        for (int c = 0; c < 3; ++c) {
            total.sum[c] += m.sum[c];
            total.sum_sq[c] += m.sum_sq[c];
        }
    const double n = double(options.samples);
    FurnaceResult result;
    for (int c = 0; c < 3; ++c) {
        double mean = total.sum[c] / n;
        double variance = std::max(0.0, total.sum_sq[c] / n - mean * mean);
        result.albedo[c] = Float(mean);
        result.std_error[c] = Float(n > 1 ? std::sqrt(variance / (n - 1)) : 0.0);
    }
    return result;
}

}  // namespace loom::fiber
