#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <loom/fiber/chiang.h>
#include <loom/fiber/thread.h>
#include <loom/inverse/capture.h>
#include <loom/inverse/uncertainty.h>
#include <loom/render/material.h>

namespace loom::inverse {

/// \brief The parameters of an inverted fiber model: the thread BCSDF (Xia et al.
/// supplement eq. 4) or one Chiang fiber (Chiang et al. 2016).
using FiberParams =
    std::variant<fiber::ThreadParams<double, 3>, fiber::ChiangParams<double, 3>>;

/// "thread" or "chiang": the `model` of the loom.thread/1 file that holds \p params.
std::string_view model_name(const FiberParams& params);

/// \p params as a fiber material (in the renderer's precision). Throws Error for a value
/// out of range.
render::Material fiber_material(const FiberParams& params);

/// Which model an inversion fits to the photos.
enum class ModelChoice {
    Thread,  ///< the thread BCSDF
    Chiang,  ///< a single Chiang fiber: sigma_a, beta_m, beta_n, tilt (eta fixed)
    Auto,    ///< both, keeping the one with the smaller validation error
};

/// "thread", "chiang", "auto"; the inverse. parse_model_choice throws Error otherwise.
std::string_view model_choice_name(ModelChoice choice);
ModelChoice parse_model_choice(std::string_view name);

/// The thread BCSDF's default parameters with sigma_a 0.5 in every channel.
inline fiber::ThreadParams<double, 3> default_initial() {
    fiber::ThreadParams<double, 3> t;
    t.sigma_a = Spectrum<double, 3>(0.5);
    return t;
}

/// A Chiang fiber with sigma_a 0.5 in every channel, both roughnesses 0.3, no tilt.
inline fiber::ChiangParams<double, 3> default_initial_chiang() {
    fiber::ChiangParams<double, 3> c;
    c.sigma_a = Spectrum<double, 3>(0.5);
    c.alpha = 0;
    return c;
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
    std::string_view model;  ///< model_name() of params
    int stage = 0;
    int iteration = 0;        ///< counts Adam's iterations, then the refinement's
    bool refinement = false;  ///< a Levenberg-Marquardt evaluation (InvertStage)
    bool validation = false;  ///< a refit with one photo held back (auto's rotation)
    double loss = 0;
    FiberParams params;  ///< where it was evaluated
};

struct InvertOptions {
    ModelChoice model = ModelChoice::Auto;
    /// Coarse to fine; each stage starts from the previous one's best parameters.
    /// Many samples per rendered pixel, most in the last stage: the renders' variance
    /// adds to the loss and blurs its minimum along the directions the photos barely
    /// determine (docs/inversion.md). The last stage's few Adam steps adapt to its new
    /// sampling and Levenberg-Marquardt finishes (30 Adam steps there lowered the loss
    /// less than one of its steps).
    std::vector<InvertStage> stages = {{32, 32, 150}, {64, 32, 100}, {64, 128, 5, 12}};
    /// The Chiang fiber's: its six parameters have no valley like the thread's sigma_a
    /// against the lambdas, and a quarter of the thread's work finds them
    /// (bench/invert_models, docs/inversion.md).
    std::vector<InvertStage> chiang_stages = {{32, 32, 100}, {64, 32, 40, 8}};
    /// The starting points of the two models (a bounded parameter that starts on its
    /// bound cannot leave it: its map is flat there). Their eta is the fiber's index,
    /// held fixed unless free_eta.
    fiber::ThreadParams<double, 3> initial = default_initial();
    fiber::ChiangParams<double, 3> initial_chiang = default_initial_chiang();
    bool free_eta = false;
    /// false: both models' cuticle tilt held at its initial value (0 by default: the
    /// thread is then the supplement's eq. 4 exactly).
    bool free_tilt = true;
    /// The thread's scale factors inverted: three constants, or eq. 5's seven
    /// coefficients (from the initial lambdas if those are constants).
    fiber::ScaleForm scale = fiber::ScaleForm::Constant;
    /// Scattering events on the thread per replayed path (replay.h): a bright thread
    /// sends a few percent of its light through more than three.
    int vertices = 6;
    std::uint64_t seed = 0;
    /// Photos of the same thread not trained on, in the same scene units: each model
    /// is validated on them (otherwise, with Auto, on the training photos in rotation).
    const Capture* heldout = nullptr;
    /// Levenberg-Marquardt evaluations of each rotation's refit (Auto without heldout).
    int validation_refinements = 3;
    const std::atomic<bool>* stop = nullptr;  ///< keeps the best parameters so far
    std::function<void(const InvertStep&)> progress;  ///< after every evaluation
};

/// One view's relative RMS difference between a model's replayed render and the photo.
struct ViewError {
    std::string name;
    double relative_rms = 0;
};

/// One model fitted to the photos.
struct ModelFit {
    FiberParams params;  ///< the best of the last stage reached
    double loss = 0;
    std::vector<double> losses;  ///< every iteration, all stages in order
    int iterations = 0;
    bool complete = true;  ///< false if stopped
    /// Standard errors and loose directions at the end (empty if stopped early).
    Uncertainty uncertainty;
    /// Per held-out photo (InvertOptions::heldout), or per training photo refitted
    /// without it (Auto's rotation): sqrt of its relative L2 loss at the last stage's
    /// resolution. Empty if the model was not validated.
    std::vector<ViewError> validation;
    bool rotation = false;  ///< validation comes from the rotation

    /// The mean of the validation errors (NaN if there are none).
    double validation_error() const;
};

struct InvertResult {
    std::vector<ModelFit> fits;  ///< the models fitted, thread first
    std::size_t chosen = 0;      ///< the kept one
    /// Plain advice on what the photos cannot tell (photo_lighting.h, uncertainty.h).
    std::vector<std::string> warnings;
    bool complete = true;  ///< false if stopped

    const ModelFit& best() const { return fits.at(chosen); }
};

/// \brief The names of the thread's inverted parameters, in their order
/// (fiber::for_each_param in fiber/thread.h): sigma_a (3), alpha_p (3), beta_p (3), the
/// tilt, then lambda_p (3) or eq. 5's r0a r0b r0c r1a r2a r2b r2c.
std::vector<std::string> parameter_names(
    fiber::ScaleForm form = fiber::ScaleForm::Constant);

/// \brief The relative L2 loss of \p params over the capture's photos at \p stage:
/// sum over photos of sum_masked |render - photo|^2 / sum_masked |photo|^2, renders by
/// path replay (replay.h, bounces proposed from \p params), photos box-filtered to the
/// stage's resolution. (The renders' own variance adds to it and so favours parameters
/// with quieter renders; the decorrelated product of two replays' errors would not, but
/// with samples held fixed Adam learns to exploit its noise: narrow lobes whose spikes
/// miss each other score below zero.)
double capture_loss(const Capture& capture, const FiberParams& params,
                    const InvertStage& stage, int vertices, std::uint64_t seed);

/// \brief Fiber-model parameters from the capture's photos: per model, Adam
/// (fit/adam.h) on its bounded parameters (the bounds of its parameter list), exact
/// gradients by Dual numbers through the replayed renders, coarse to fine
/// (InvertOptions::stages), Levenberg-Marquardt steps last; then its uncertainty, its
/// validation and, from the photos' lighting, warnings about what they cannot tell.
/// The same model gives the same fit alone and within Auto. Throws Error for a capture
/// without photos, photos that do not match their cameras, or bad stages.
InvertResult invert(const Capture& capture, const InvertOptions& options);

}  // namespace loom::inverse
