#pragma once

#include <optional>

#include <loom/core/rng.h>
#include <loom/math/sampling.h>
#include <loom/render/emitters.h>
#include <loom/render/two_scale_walk.h>

namespace loom::render {

/// \brief The power heuristic's weight of a sample drawn with density \p pdf against a
/// second strategy of density \p other, divided by \p pdf: the factor a
/// multiple-importance estimate multiplies the sample's value by.
inline float mis_weight_over_pdf(float pdf, float other) {
    return power_heuristic(pdf, other) / pdf;
}

/// \brief Next-event estimation at the vertices of a two-scale walk, and the weights of
/// emission that a path reaches by sampling a material (multiple importance sampling of
/// emitter and material sampling with the power heuristic; delta lights and delta
/// bounces are not weighted).
class DirectLighting {
public:
    /// The emitters of \p scene, seen through \p walk (which must outlive this).
    DirectLighting(const Scene& scene, const TwoScaleWalk& walk);

    const Emitters& emitters() const { return m_emitters; }

    /// \brief Light from the emitter that \p select picks (Emitters::sample's u_select)
    /// arriving at \p v, the vertex \p ray's walk reached, unoccluded; nullopt if none
    /// or blocked.
    std::optional<EmitterSample> sample_visible(const WalkRay& ray, const HitPoint& v,
                                                float select, Point2f u) const;

    /// \brief One emitter sample of the light that material \p m at vertex \p v scatters
    /// towards \p wo, times the path throughput \p beta and the MIS weight against
    /// material sampling: beta f L w / pdf. Three numbers from \p rng unless \p m is
    /// delta or there are no emitters (then 0 and none).
    RGB estimate(const WalkRay& ray, const HitPoint& v, const Material& m,
                 const Vec3f& wo, const RGB& beta, Rng& rng) const;

    /// \brief The MIS weight of the environment's light along \p d reached by a material
    /// sample of density \p prev_pdf (0: a camera ray or a delta bounce, weight 1).
    float environment_weight(const Vec3f& d, float prev_pdf) const;
    /// \brief The MIS weight of emitting shape \p shape's light reached at \p v from
    /// \p prev_p by a material sample of density \p prev_pdf (0: weight 1).
    float area_weight(int shape, const Point3f& prev_p, const HitPoint& v,
                      float prev_pdf) const;

private:
    const TwoScaleWalk& m_walk;
    Emitters m_emitters;
};

}  // namespace loom::render
