#pragma once

#include <cstdint>

#include <loom/fiber/bcsdf.h>

namespace loom::fiber {

/// How the directional-albedo integral over wi is estimated.
enum class FurnaceEstimator {
    Sampled,  ///< wi from the model's own sampling routine, weight value / pdf
    Uniform,  ///< wi uniform on the sphere, weight 4 pi value (independent of sample())
};

struct FurnaceOptions {
    double theta_o_deg = 0;  ///< longitudinal angle of wo, in (-90, 90) degrees
    std::uint64_t samples = 1 << 20;
    std::uint64_t seed = 0;
    FurnaceEstimator estimator = FurnaceEstimator::Sampled;
};

/// Mean albedo per channel and the standard error of that mean.
struct FurnaceResult {
    RGB albedo;
    RGB std_error;
};

/// \brief The directional albedo of a fiber, a(theta_o) = (1/2) int_{-1}^{1} int S(wo,
/// wi) d wi dh, by Monte Carlo over h uniform in [-1, 1] and wi from \p
/// options.estimator.
///
/// For sigma_a = 0 an energy-conserving model gives 1 in every channel: the white furnace
/// test of pbrt and Mitsuba. Work is split into fixed units with their own RNG streams
/// and reduced in unit order, so the result is a function of the seed alone. Shows a
/// progress bar for long runs. Throws Error for theta_o outside (-90, 90) or samples
/// outside [1, 1e11].
FurnaceResult directional_albedo(const Bcsdf& model, const FurnaceOptions& options);

}  // namespace loom::fiber
