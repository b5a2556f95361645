#pragma once

#include <optional>
#include <vector>

#include <loom/render/scene.h>

namespace loom::render {

/// Light arriving at a point from one sampled emitter.
struct EmitterSample {
    Vec3f wi;            ///< unit direction towards the emitter
    RGB radiance;        ///< arriving radiance (intensity / d^2 for a point light)
    float distance = 0;  ///< to the emitter; infinity for lights at infinity
    float pdf = 0;       ///< solid-angle density, selection included; 0 for delta
    bool delta = false;  ///< a point or directional light (no MIS)
};

/// \brief Every emitter of a scene (lights and emitting meshes) for next-event
/// estimation, each chosen in proportion to the power it sends into the sphere around the
/// shapes that receive light (after pbrt-v4's power light sampler, which counts all of
/// an emitter's power): a point light I times the sphere's solid angle from it, an
/// emitting triangle L A cos(towards the sphere) times that solid angle, a light at
/// infinity its radiance or irradiance over the sphere (4 pi^2 r^2 L, pi r^2 E);
/// luminances; uniformly if all are black. Emitting meshes are sampled by area.
class Emitters {
public:
    explicit Emitters(const Scene& scene);

    bool empty() const { return m_count == 0; }
    /// Light towards \p p from one emitter chosen with \p u_select.
    std::optional<EmitterSample> sample(const Point3f& p, float u_select,
                                        Point2f u) const;
    /// The radiance of the lights at infinity along \p direction.
    RGB environment(const Vec3f& direction) const;
    /// The density with which sample() at \p p picks \p direction towards the
    /// environment.
    float environment_pdf(const Vec3f& direction) const;
    /// The density with which sample() at \p p reaches point \p q of emitting shape
    /// \p shape, whose unit geometric normal there is \p n.
    float area_pdf(int shape, const Point3f& p, const Point3f& q, const Vec3f& n) const;

private:
    struct AreaEmitter {
        int shape;
        std::vector<float> cdf;  ///< triangle areas, cumulative
        float area;
    };
    const Scene& m_scene;
    std::vector<int> m_lights;  ///< indices into Scene::lights
    std::vector<AreaEmitter> m_areas;
    std::vector<int> m_area_of_shape;  ///< per shape: index into m_areas or -1
    int m_count = 0;
    /// Per emitter (the lights, then the areas): its probability of being chosen, and
    /// their running sum from 0 (m_count + 1 entries).
    std::vector<float> m_select, m_cdf;
};

/// The unit geometric normal of triangle \p t of \p mesh (counter-clockwise front).
Vec3f triangle_normal(const TriangleMesh& mesh, std::uint32_t t);

}  // namespace loom::render
