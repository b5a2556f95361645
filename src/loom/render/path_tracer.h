#pragma once

#include <atomic>
#include <cstdint>
#include <optional>

#include <loom/core/rng.h>
#include <loom/render/direct_lighting.h>
#include <loom/render/image.h>
#include <loom/render/scene.h>
#include <loom/render/two_scale_walk.h>

namespace loom::render {

/// \brief Unidirectional path tracing with next-event estimation and multiple importance
/// sampling (power heuristic) of emitter and material sampling, Russian roulette from
/// Scene::rr_depth (survival min(0.95, max throughput)), Mitsuba's max_depth. Fibers are
/// shaded in the fiber frame of fiber_frame.h with h from the hit point; rays leaving a
/// fiber through it (TT, shadow rays towards the far side) start just inside it and
/// cross it unseen (curves are hit from outside only, hit_point.h's spawn_origin).
///
/// The path's vertices come from a TwoScaleWalk (two-scale fabrics, supplement sec. 3:
/// next-event estimation at every micro vertex, lights sampled from the macro hit
/// point), its light from DirectLighting; render() drives it over the pixels.
class PathTracer {
public:
    /// Throws Error for the scenes TwoScaleWalk and Emitters reject.
    explicit PathTracer(const Scene& scene);

    /// Radiance arriving at \p o from direction -\p d.
    RGB radiance(Point3f o, Vec3f d, Rng& rng) const;
    const Scene& scene() const { return m_walk.scene(); }

private:
    TwoScaleWalk m_walk;
    DirectLighting m_lights;
};

/// Settings of one image render.
struct RenderOptions {
    std::optional<std::uint64_t> seed = std::nullopt;  ///< nullopt: the scene's
    int spp = 0;                                       ///< 0: the scene's
    const std::atomic<bool>* stop = nullptr;  ///< set to stop after the running tiles
    bool progress = true;
};

struct RenderResult {
    Image image;
    int tiles = 0, tiles_done = 0;  ///< less than tiles if stopped
    double seconds = 0;
    std::uint64_t samples = 0;  ///< camera samples taken
};

/// \brief Renders the scene's camera view: 16 x 16 pixel tiles in parallel, every pixel's
/// samples from its own stream Rng(seed, pixel index), so the image is the same at any
/// thread count. A stopped render keeps its finished tiles (the rest black).
RenderResult render(const Scene& scene, const RenderOptions& options);

}  // namespace loom::render
