#pragma once

#include <atomic>
#include <functional>
#include <vector>

#include <loom/fiber/thread.h>
#include <loom/inverse/capture.h>

namespace loom::inverse {

/// The thread BCSDF's default parameters with sigma_a 0.5 in every channel.
inline fiber::ThreadParams<double, 3> default_initial() {
    fiber::ThreadParams<double, 3> t;
    t.sigma_a = Spectrum<double, 3>(0.5);
    return t;
}

/// One resolution / sample-count level of the coarse-to-fine inversion.
struct InvertStage {
    /// The rendered images' longer side: photos are box-filtered by the largest factor
    /// that divides both their sides and leaves at least this many pixels (0: full
    /// resolution). The cost of a stage is then that of its size, whatever the photos'.
    int size = 0;
    int spp = 16;          ///< replay samples per rendered pixel
    int iterations = 100;  ///< Adam's at most
    /// Levenberg-Marquardt evaluations after Adam, at most: Gauss-Newton steps follow
    /// the curved valleys (sigma_a against the lambdas) that Adam crawls along.
    int refinements = 0;
};

/// One evaluation of the loss, as reported to InvertOptions::progress.
struct InvertStep {
    int stage = 0;
    int iteration = 0;        ///< counts Adam's iterations, then the refinement's
    bool refinement = false;  ///< a Levenberg-Marquardt evaluation (InvertStage)
    double loss = 0;
    fiber::ThreadParams<double, 3> params;  ///< where it was evaluated
};

struct InvertOptions {
    /// Coarse to fine; each stage starts from the previous one's best parameters.
    /// Many samples per rendered pixel, most in the last stage: the renders' variance
    /// adds to the loss and blurs its minimum along the directions the photos barely
    /// determine (docs/inversion.md).
    std::vector<InvertStage> stages = {{32, 32, 150}, {64, 32, 100}, {64, 128, 30, 12}};
    /// The starting point: the thread BCSDF's defaults with sigma_a 0.5 (a bounded
    /// parameter that starts on its bound cannot leave it: its map is flat there).
    fiber::ThreadParams<double, 3> initial = default_initial();
    /// The scale factors inverted: three constants, or eq. 5's seven coefficients (from
    /// the initial lambdas if those are constants).
    fiber::ScaleForm scale = fiber::ScaleForm::Constant;
    /// Scattering events on the thread per replayed path (replay.h): a bright thread
    /// sends a few percent of its light through more than three.
    int vertices = 6;
    std::uint64_t seed = 0;
    const std::atomic<bool>* stop = nullptr;  ///< keeps the best parameters so far
    std::function<void(const InvertStep&)> progress;  ///< after every evaluation
};

struct InvertResult {
    fiber::ThreadParams<double, 3> params;  ///< the best of the last stage reached
    double loss = 0;
    std::vector<double> losses;  ///< every iteration, all stages in order
    int iterations = 0;
    bool complete = true;  ///< false if stopped
};

/// \brief The names of the inverted parameters, in their order: the thread's free
/// parameters with scale factors of \p form (fiber::for_each_param in fiber/thread.h):
/// sigma_a (3), alpha_p (3), beta_p (3), then lambda_p (3) or eq. 5's r0a r0b r0c r1a r2a
/// r2b r2c.
std::vector<std::string> parameter_names(
    fiber::ScaleForm form = fiber::ScaleForm::Constant);

/// \brief The relative L2 loss of \p params over the capture's photos at \p stage:
/// sum over photos of sum_masked |render - photo|^2 / sum_masked |photo|^2, renders by
/// path replay (replay.h, bounces proposed from \p params), photos box-filtered to the
/// stage's resolution. (The renders' own variance adds to it and so favours parameters
/// with quieter renders; the decorrelated product of two replays' errors would not, but
/// with samples held fixed Adam learns to exploit its noise: narrow lobes whose spikes
/// miss each other score below zero.)
double capture_loss(const Capture& capture, const fiber::ThreadParams<double, 3>& params,
                    const InvertStage& stage, int vertices, std::uint64_t seed);

/// \brief Thread BCSDF parameters from the capture's photos: Adam (fit/adam.h) on the
/// bounded parameters of parameter_names() (the bounds of the thread's parameter list),
/// exact gradients by Dual numbers through the replayed renders, coarse to fine
/// (InvertOptions::stages). The stages are generic over the model's parameter list;
/// the thread is the one model inverted.
InvertResult invert(const Capture& capture, const InvertOptions& options);

}  // namespace loom::inverse
