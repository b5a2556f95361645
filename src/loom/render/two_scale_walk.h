#pragma once

#include <memory>
#include <optional>
#include <vector>

#include <loom/render/accel.h>
#include <loom/render/hit_point.h>
#include <loom/render/micro_patch.h>
#include <loom/render/scene.h>

namespace loom::render {

/// The tangent frame of a fabric's macro mesh at a hit (x along dp/du, z the shading
/// normal) and the hit's UV.
struct MacroFrame {
    Point3f p;
    Vec3f t, b, n;
    Point2f uv;
    Vec3f to_local(const Vec3f& w) const { return {dot(w, t), dot(w, b), dot(w, n)}; }
    Vec3f to_world(const Vec3f& w) const { return t * w.x + b * w.y + n * w.z; }
};

/// A path's position inside a fabric: the macro frame it entered by and, in patch
/// space, the origin of its next ray and its last micro vertex.
struct MicroState {
    int fabric = -1;
    MacroFrame frame;
    Point3f origin;
    HitPoint local;  ///< the last micro vertex, in patch space
};

/// \brief Where a path is in a two-scale scene: its next ray in world space and, while
/// it is inside a fabric's slab, its micro state (the ray then starts at micro->origin
/// in patch space).
struct WalkRay {
    Point3f o;
    Vec3f d;
    std::optional<MicroState> micro;
};

/// \brief The next vertex of a path: a surface of the macro scene, a yarn of a fabric
/// (shaded in world space, placed at the macro hit, where lights are sampled from), or
/// none (the ray escaped to infinity, or was lost in the cloth).
struct PathVertex {
    enum class Kind { Escaped, Lost, Surface, Yarn };
    Kind kind = Kind::Escaped;
    HitPoint point;
    const Material* material = nullptr;  ///< Surface and Yarn
    int shape = -1;                      ///< Surface: the shape hit
};

/// \brief The two-scale traversal of a scene (supplement sec. 3): the macro scene's
/// accelerator and one MicroPatch per Scene::fabrics, walked together.
///
/// A ray reaching a fabric's macro mesh enters patch space through the tangent frame of
/// the mesh's UVs (x along dp/du, z the normal) at the slab's face on its side, is
/// traced through the infinitely repeated patch, and returns to the macro scene, from
/// the macro hit point, when it leaves the slab through its top or bottom; neither
/// crossing is a vertex. A ray along the cloth (|d_z| < 1e-6 in the frame) passes by.
/// The macro surface is flat at the patch's scale (its curvature enters through the
/// frame of each hit only).
class TwoScaleWalk {
public:
    /// Throws Error for a shape without a material, a fabric that is missing, not on a
    /// triangle mesh with UVs, has yarns without fiber materials or a patch size in UV
    /// units that is not positive, and for the errors of MicroPatch.
    explicit TwoScaleWalk(const Scene& scene);

    /// The next vertex along \p ray; updates ray.micro as the ray enters or leaves a
    /// fabric (ray.micro->local is the yarn vertex found).
    PathVertex next(WalkRay& ray) const;
    /// Points \p ray from vertex \p v (returned by next(ray)) along unit \p d.
    void spawn(WalkRay& ray, const HitPoint& v, const Vec3f& d) const;
    /// \brief True if nothing blocks the way from \p v (returned by next(ray)) along
    /// \p w for \p distance: inside a fabric the yarns of the patch until the ray leaves
    /// the slab, then the macro scene from the macro hit point.
    bool visible(const WalkRay& ray, const HitPoint& v, const Vec3f& w,
                 float distance) const;

    const Scene& scene() const { return m_scene; }
    const Accel& accel() const { return m_accel; }

private:
    const Scene& m_scene;
    Accel m_accel;
    std::vector<std::unique_ptr<MicroPatch>> m_patches;  ///< per Scene::fabrics
};

}  // namespace loom::render
