#pragma once

#include <atomic>
#include <functional>
#include <vector>

#include <loom/fiber/thread.h>
#include <loom/inverse/capture.h>

namespace loom::inverse {

/// One resolution / sample-count level of the coarse-to-fine inversion.
struct InvertStage {
    int downsample = 1;  ///< photo pixels per rendered pixel along each side
    int spp = 16;        ///< replay samples per rendered pixel
    int iterations = 100;
};

struct InvertOptions {
    /// Coarse to fine; each stage starts from the previous one's best parameters.
    std::vector<InvertStage> stages = {{4, 8, 150}, {2, 8, 100}, {1, 8, 60}};
    fiber::ThreadParams<double, 3> initial;  ///< the starting point (constant lambdas)
    std::uint64_t seed = 0;
    const std::atomic<bool>* stop = nullptr;  ///< keeps the best parameters so far
    /// Called after every iteration: stage, iteration, loss, current parameters.
    std::function<void(int, int, double, const fiber::ThreadParams<double, 3>&)> progress;
};

struct InvertResult {
    fiber::ThreadParams<double, 3> params;  ///< the best of the last stage reached
    double loss = 0;
    std::vector<double> losses;  ///< every iteration, all stages in order
    int iterations = 0;
    bool complete = true;  ///< false if stopped
};

/// The names of the inverted parameters, in their order: sigma_a (3), alpha_p (3),
/// beta_p (3), lambda_p (3) of the thread BCSDF (constant scale factors).
std::vector<std::string> parameter_names();

/// \brief The relative L2 loss of \p params over the capture's photos at \p stage:
/// sum over photos of sum_masked |render - photo|^2 / sum_masked |photo|^2, renders by
/// path replay (replay.h), photos box-filtered to the stage's resolution.
double capture_loss(const Capture& capture, const fiber::ThreadParams<double, 3>& params,
                    const InvertStage& stage, std::uint64_t seed);

/// \brief Thread BCSDF parameters from the capture's photos: Adam (fit/adam.h) on the
/// bounded parameters of parameter_names(), exact gradients by Dual numbers through the
/// replayed renders, coarse to fine (InvertOptions::stages).
InvertResult invert(const Capture& capture, const InvertOptions& options);

}  // namespace loom::inverse
