#include <cmath>

#include <loom/core/error.h>
#include <loom/render/two_scale_walk.h>

namespace loom::render {

namespace {

MacroFrame macro_frame(const TriangleMesh& mesh, const Hit& hit, const HitPoint& v) {
    const auto& tri = mesh.triangles[hit.prim];
    auto pos = [&](int k) {
        const auto& q = mesh.positions[tri[std::size_t(k)]];
        return Point3f(q.x, q.y, q.z);
    };
    auto uv = [&](int k) { return mesh.uvs[tri[std::size_t(k)]]; };
    const float b1 = hit.u, b2 = hit.v, b0 = 1 - b1 - b2;
    MacroFrame f;
    f.p = v.p;
    f.uv = {uv(0).x * b0 + uv(1).x * b1 + uv(2).x * b2,
            uv(0).y * b0 + uv(1).y * b1 + uv(2).y * b2};
    const Vec3f e1 = pos(1) - pos(0), e2 = pos(2) - pos(0);
    const float du1 = uv(1).x - uv(0).x, dv1 = uv(1).y - uv(0).y;
    const float du2 = uv(2).x - uv(0).x, dv2 = uv(2).y - uv(0).y;
    const float det = du1 * dv2 - dv1 * du2;
    f.n = v.shading.frame.z;
    Vec3f dpdu = std::abs(det) > 1e-12f ? (e1 * dv2 - e2 * dv1) / det : e1;
    dpdu = dpdu - f.n * dot(dpdu, f.n);
    if (!(length_squared(dpdu) > 0)) dpdu = v.shading.frame.x;
    f.t = normalize(dpdu);
    f.b = cross(f.n, f.t);
    return f;
}

/// \p v with its frame and normals rotated from patch space to world space by \p f and
/// its position put at the macro hit (where lights are sampled from).
HitPoint to_world(const HitPoint& v, const MacroFrame& f) {
    HitPoint w = v;
    w.p = f.p;
    w.shading.frame = {f.to_world(v.shading.frame.x), f.to_world(v.shading.frame.y),
                       f.to_world(v.shading.frame.z)};
    w.ng = f.to_world(v.ng);
    w.front = f.to_world(v.front);
    return w;
}

/// A macro-surface point of the fabric's mesh facing \p side of its normal, to spawn
/// rays that leave the cloth.
HitPoint cloth_side(const MacroFrame& f, float side) {
    HitPoint h;
    h.p = f.p;
    h.ng = h.front = f.n * side;
    h.shading.frame = Frame<float>::from_z(h.ng);
    return h;
}

}  // namespace

TwoScaleWalk::TwoScaleWalk(const Scene& scene) : m_scene(scene), m_accel(scene) {
    const int materials = int(scene.materials.size());
    for (const Shape& s : scene.shapes) {
        require(s.material >= 0 && s.material < materials, "a shape has no material",
                "scene");
        if (s.fabric < 0) continue;
        require(s.fabric < int(scene.fabrics.size()), "a shape names a missing fabric",
                "scene");
        const auto* mesh = std::get_if<TriangleMesh>(&s.geometry);
        require(mesh && mesh->uvs.size() == mesh->positions.size(),
                "a two-scale fabric needs a triangle mesh with UVs", "fabric");
    }
    for (const FabricDesc& f : scene.fabrics) {
        for (int m : {f.warp_material, f.weft_material})
            require(m >= 0 && m < materials
                        && std::holds_alternative<FiberMaterial>(
                            scene.materials[std::size_t(m)]),
                    fmt::format("a fabric's yarns need fiber materials ({})",
                                fiber::model_names()),
                    "fabric");
        require(std::isfinite(f.patch_u) && std::isfinite(f.patch_v) && f.patch_u > 0
                    && f.patch_v > 0,
                "a fabric's patch size in UV units must be positive", "fabric");
        m_patches.push_back(std::make_unique<MicroPatch>(f));
    }
}

PathVertex TwoScaleWalk::next(WalkRay& ray) const {
    PathVertex v;
    for (;;) {
        if (ray.micro) {
            // Inside a fabric: the next micro vertex, or back to the macro scene.
            MicroState& micro = *ray.micro;
            const MicroPatch& patch = *m_patches[std::size_t(micro.fabric)];
            const Vec3f dl = micro.frame.to_local(ray.d);
            const MicroTrace mt = patch.trace(micro.origin, dl);
            if (!mt.hit) {
                if (mt.exit == 0) {  // lost in the cloth
                    v.kind = PathVertex::Kind::Lost;
                    return v;
                }
                ray.o = spawn_origin(cloth_side(micro.frame, float(mt.exit)), ray.d);
                ray.micro.reset();
                continue;
            }
            Point3f axis;
            float radius;
            Vec3f tangent;
            patch.curve_point(*mt.hit, &axis, &radius, &tangent);
            micro.local = fiber_hit_point(mt.hit->p, mt.hit->ng, tangent, radius, dl);
            const FabricDesc& f = m_scene.fabrics[std::size_t(micro.fabric)];
            v.kind = PathVertex::Kind::Yarn;
            v.point = to_world(micro.local, micro.frame);
            v.material = &m_scene.materials[std::size_t(mt.hit->warp ? f.warp_material
                                                                     : f.weft_material)];
            return v;
        }
        const std::optional<Hit> hit =
            m_accel.intersect(ray.o, ray.d, 0, float(Infinity));
        if (!hit) return v;
        const Shape& shape = m_scene.shapes[std::size_t(hit->shape)];
        v.point = make_hit_point(m_scene, m_accel, *hit, ray.o, ray.d);
        if (shape.fabric < 0) {
            v.kind = PathVertex::Kind::Surface;
            v.material = &m_scene.materials[std::size_t(shape.material)];
            v.shape = hit->shape;
            return v;
        }
        // Into patch space at the slab's face on the ray's side.
        const MicroPatch& patch = *m_patches[std::size_t(shape.fabric)];
        const FabricDesc& f = m_scene.fabrics[std::size_t(shape.fabric)];
        const MacroFrame frame =
            macro_frame(std::get<TriangleMesh>(shape.geometry), *hit, v.point);
        const Vec3f dl = frame.to_local(ray.d);
        if (std::abs(dl.z) < 1e-6f) {  // along the cloth: pass by
            ray.o = v.point.p + ray.d * (1e-4f * std::max(1.0f, hit->t));
            continue;
        }
        const Point3f at(frame.uv.x / f.patch_u * f.ax, frame.uv.y / f.patch_v * f.by, 0);
        const float face = dl.z < 0 ? patch.z_max() : patch.z_min();
        ray.micro =
            MicroState{shape.fabric, frame, patch.wrap(at + dl * (face / dl.z)), {}};
    }
}

void TwoScaleWalk::spawn(WalkRay& ray, const HitPoint& v, const Vec3f& d) const {
    ray.d = d;
    if (ray.micro)
        ray.micro->origin = spawn_origin(ray.micro->local, ray.micro->frame.to_local(d));
    else
        ray.o = spawn_origin(v, d);
}

bool TwoScaleWalk::visible(const WalkRay& ray, const HitPoint& v, const Vec3f& w,
                           float distance) const {
    Point3f from = spawn_origin(v, w);
    if (ray.micro) {
        // Through the yarns to the slab's face, then the macro scene from the cloth.
        const Vec3f wl = ray.micro->frame.to_local(w);
        if (m_patches[std::size_t(ray.micro->fabric)]->occluded(
                spawn_origin(ray.micro->local, wl), wl))
            return false;
        from = spawn_origin(cloth_side(ray.micro->frame, wl.z >= 0 ? 1.0f : -1.0f), w);
    }
    const float reach = std::isinf(distance)
                            ? float(Infinity)
                            : loom::distance(from, v.p + w * distance) * (1 - 1e-4f);
    return !m_accel.occluded(from, w, 0, reach);
}

}  // namespace loom::render
