#pragma once

#include <array>
#include <functional>
#include <optional>
#include <string>

#include <loom/inverse/capture.h>
#include <loom/inverse/invert.h>
#include <loom/predict/cloth_cylinder.h>
#include <loom/render/image_compare.h>
#include <loom/render/path_tracer.h>
#include <loom/yarn/weave.h>

namespace loom::predict {

/// How predict() inverts, weaves and renders.
struct PredictOptions {
    /// The inversion's settings; its stop ends every step of the prediction.
    inverse::InvertOptions invert;
    std::string pattern = "plain";  ///< a built-in weave (yarn::builtin_draft)
    /// The cloth's density (yarn::at_density; 0: the draft's own): a cotton or rayon
    /// plain weave's.
    yarn::Density density{30, 30};
    /// Threads as thick as this times their spacing (yarn::with_thickness; 0: the
    /// draft's): a closed cloth, its yarns flattened to fit (yarn::section_room).
    double thickness = 0.9;
    ClothCylinder cylinder;  ///< the cloth's scene; its res and spp the render's
    /// The fiber materials of the warp and weft yarns the photos really show (a
    /// synthetic capture's truth): the cloth woven from them is rendered and compared.
    std::optional<std::array<render::Material, 2>> reference_yarns;
};

/// The cloth of the reference yarns against the predicted one (compare_reference).
struct ReferenceCloth {
    render::Scene scene;  ///< the predicted cloth's scene with the reference yarns
    render::Image image;  ///< the mean of two renders at half the spp (seeds 2, 3)
    int block = 1;        ///< block side in pixels: 1/32 of the image
    render::BlockComparison difference;  ///< the predicted cloth against image
    double noise = 0;  ///< the relative RMS block difference the renders' noise makes
    double seconds = 0;
};

/// What predict() made, step by step (each filled when its step has finished).
struct Prediction {
    inverse::InvertResult inversion;
    double invert_seconds = 0;
    yarn::Weave weave;
    double weave_seconds = 0;
    render::Scene scene;         ///< the cloth on the cylinder, in the inverted model
    render::RenderResult cloth;  ///< its render, seed 1 (partial if stopped)
    std::optional<ReferenceCloth> reference;
    bool complete = false;  ///< false: stopped (options.invert.stop) before the end
};

/// The steps of predict(), in order.
enum class PredictStep {
    Inverted,  ///< Prediction::inversion (only if the inversion finished)
    Woven,     ///< Prediction::weave
    Rendered,  ///< Prediction::scene and cloth, also when the render was stopped
    Compared,  ///< Prediction::reference
};

/// Called after every finished step with the prediction so far (to write its artefacts).
using PredictHook = std::function<void(PredictStep, const Prediction&)>;

/// \brief The thread BCSDF \p params as a fiber material (in the renderer's precision).
render::Material thread_material(const fiber::ThreadParams<double, 3>& params);

/// \brief Renders the cloth of \p scene (the predicted cloth's scene) with the yarns
/// \p reference and compares \p cloth, the predicted cloth's image, with it over blocks
/// of 1/32 of the image wholly on the cloth (render::compare_blocks). The reference is
/// rendered as two halves of the scene's spp with independent seeds (2, 3); how far they
/// differ gives the part of the difference the renders' noise alone makes (their
/// difference is twice the noise of their mean, and two renders of that noise differ by
/// sqrt(2) times it). Nullopt if \p stop ends a render early.
std::optional<ReferenceCloth> compare_reference(
    const render::Scene& scene, const render::Image& cloth,
    const std::array<render::Material, 2>& reference, const std::atomic<bool>* stop);

/// \brief `loom predict` as values (Xia et al. sec. 5): the fiber model inverted from
/// \p capture's photos (options.invert.model: the thread BCSDF, a Chiang fiber, or the
/// one that validates better), a patch woven in options.pattern (flatness 0.6, relaxed,
/// two plies per yarn), the cloth of that patch in the inverted model on
/// options.cylinder, rendered with seed 1, and, with options.reference_yarns, the same
/// cloth in those yarns compared with it. \p on_step runs after every finished step.
/// Throws Error for an unknown pattern or out-of-range settings; returns with complete
/// false where options.invert.stop ended it (the steps before it finished and reported).
Prediction predict(const inverse::Capture& capture, const PredictOptions& options,
                   const PredictHook& on_step = {});

}  // namespace loom::predict
