#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>

#include <loom/core/rng.h>
#include <loom/render/accel.h>
#include <loom/render/emitters.h>
#include <loom/render/image.h>
#include <loom/render/micro_patch.h>
#include <loom/render/scene.h>

namespace loom::render {

struct HitPoint;
struct MicroState;

/// \brief Unidirectional path tracing with next-event estimation and multiple importance
/// sampling (power heuristic) of emitter and material sampling, Russian roulette from
/// Scene::rr_depth (survival min(0.95, max throughput)), Mitsuba's max_depth. Fibers are
/// shaded in the fiber frame of fiber_frame.h with h from the hit point; rays leaving a
/// fiber through it (TT, shadow rays towards the far side) start past its far wall,
/// which no offset along the normal achieves on thin fibers.
///
/// Two-scale fabrics (Shape::fabric, supplement sec. 3): a path reaching the macro mesh
/// enters patch space through the tangent frame of the mesh's UVs (x along dp/du, z the
/// normal) at the slab's face on its side, is traced through the infinitely repeated
/// patch (MicroPatch) with the fiber materials and next-event estimation at every micro
/// vertex, and returns to the macro path, from the macro hit point, when it leaves the
/// slab through its top or bottom. Shadow rays from a micro vertex test the patch until
/// they leave the slab, then the macro scene from the macro hit point; lights are
/// sampled from the macro hit point. The macro surface is flat at the patch's scale (its
/// curvature enters through the frame of each hit only).
class PathTracer {
public:
    explicit PathTracer(const Scene& scene);

    /// Radiance arriving at \p o from direction -\p d.
    RGB radiance(Point3f o, Vec3f d, Rng& rng) const;
    const Scene& scene() const { return m_scene; }

private:
    /// True if nothing blocks the way from \p v along \p w for \p distance (the yarns
    /// of the fabric first when \p micro is set).
    bool visible(const HitPoint& v, const std::optional<MicroState>& micro,
                 const Vec3f& w, float distance) const;

    const Scene& m_scene;
    Accel m_accel;
    Emitters m_emitters;
    std::vector<std::unique_ptr<MicroPatch>> m_patches;  ///< per Scene::fabrics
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
