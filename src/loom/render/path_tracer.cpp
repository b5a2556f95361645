#include <cmath>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/core/parallel.h>
#include <loom/core/progress.h>
#include <loom/core/timer.h>
#include <loom/math/sampling.h>
#include <loom/render/camera.h>
#include <loom/render/hit_point.h>
#include <loom/render/path_tracer.h>

namespace loom::render {

PathTracer::PathTracer(const Scene& scene)
    : m_scene(scene), m_accel(scene), m_emitters(scene) {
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
    int fabric;
    MacroFrame frame;
    Point3f origin;
    HitPoint local;  ///< the last micro vertex, in patch space
};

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

RGB PathTracer::radiance(Point3f o, Vec3f d, Rng& rng) const {
    RGB l(0), beta(1);
    float prev_pdf = 0;  // the material pdf of the last bounce, 0 after a delta one
    Point3f prev_p = o;
    std::optional<MicroState> micro;
    const int max_depth = m_scene.max_depth < 0 ? 1 << 30 : m_scene.max_depth;
    int depth = 1;
    // The MIS weight of emission reached by material sampling against light sampling
    // (whose pdf \p light_pdf computes); 1 after a camera ray or a delta bounce.
    auto emission_weight = [&](const auto& light_pdf) {
        return depth == 1 || prev_pdf == 0 ? 1.0f
                                           : power_heuristic(prev_pdf, light_pdf());
    };
    for (;; ++depth) {
        HitPoint v;
        const Material* material = nullptr;
        if (micro) {
            // Inside a fabric: the next micro vertex, or back to the macro scene.
            const MicroPatch& patch = *m_patches[std::size_t(micro->fabric)];
            const Vec3f dl = micro->frame.to_local(d);
            const MicroTrace mt = patch.trace(micro->origin, dl);
            if (!mt.hit) {
                if (mt.exit == 0) break;  // lost in the cloth
                o = spawn_origin(cloth_side(micro->frame, float(mt.exit)), d);
                micro.reset();
                --depth;  // leaving the slab is not a vertex
                continue;
            }
            Point3f axis;
            float radius;
            Vec3f tangent;
            patch.curve_point(*mt.hit, &axis, &radius, &tangent);
            micro->local = fiber_hit_point(mt.hit->p, mt.hit->ng, tangent, radius, dl);
            v = to_world(micro->local, micro->frame);
            const FabricDesc& f = m_scene.fabrics[std::size_t(micro->fabric)];
            material = &m_scene.materials[std::size_t(mt.hit->warp ? f.warp_material
                                                                   : f.weft_material)];
        } else {
            const std::optional<Hit> hit = m_accel.intersect(o, d, 0, float(Infinity));
            if (!hit) {
                RGB le = m_emitters.environment(d);
                if (!le.is_black())
                    l += beta * le
                         * emission_weight([&] { return m_emitters.environment_pdf(d); });
                break;
            }
            const Shape& shape = m_scene.shapes[std::size_t(hit->shape)];
            v = make_hit_point(m_scene, m_accel, *hit, o, d);
            if (shape.fabric >= 0) {
                // Into patch space at the slab's face on the ray's side.
                const MicroPatch& patch = *m_patches[std::size_t(shape.fabric)];
                const FabricDesc& f = m_scene.fabrics[std::size_t(shape.fabric)];
                const MacroFrame frame =
                    macro_frame(std::get<TriangleMesh>(shape.geometry), *hit, v);
                const Vec3f dl = frame.to_local(d);
                if (std::abs(dl.z) < 1e-6f) {  // along the cloth: pass by
                    o = v.p + d * (1e-4f * std::max(1.0f, hit->t));
                    --depth;
                    continue;
                }
                const Point3f at(frame.uv.x / f.patch_u * f.ax,
                                 frame.uv.y / f.patch_v * f.by, 0);
                const float face = dl.z < 0 ? patch.z_max() : patch.z_min();
                micro = MicroState{
                    shape.fabric, frame, patch.wrap(at + dl * (face / dl.z)), {}};
                --depth;
                continue;
            }
            // Emission from the front side of an emitting mesh.
            if (shape.is_emitter() && dot(-d, v.front) > 0) {
                l += beta * shape.emitted * emission_weight([&] {
                         return m_emitters.area_pdf(hit->shape, prev_p, v.p, v.front);
                     });
            }
            material = &m_scene.materials[std::size_t(shape.material)];
        }
        if (depth >= max_depth) break;
        const Vec3f wo = -d;
        const Material& m = *material;

        // Next-event estimation.
        if (!is_delta(m) && !m_emitters.empty()) {
            const float us = rng.uniform_float();
            const Point2f ul{rng.uniform_float(), rng.uniform_float()};
            if (auto e = m_emitters.sample(v.p, us, ul)) {
                const RGB f = eval(m, v.shading, wo, e->wi);
                if (!f.is_black() && visible(v, micro, e->wi, e->distance)) {
                    const float w =
                        e->delta ? 1.0f
                                 : power_heuristic(e->pdf, pdf(m, v.shading, wo, e->wi));
                    l += beta * f * e->radiance * (e->delta ? 1.0f : w / e->pdf);
                }
            }
        }

        // Continue the path by sampling the material.
        const float uc = rng.uniform_float();
        const Point2f u{rng.uniform_float(), rng.uniform_float()};
        const std::optional<MaterialSample> bs = sample(m, v.shading, wo, uc, u);
        if (!bs) break;
        beta *= bs->weight;
        if (!std::isfinite(beta.max_component()) || beta.is_black()) break;
        prev_pdf = bs->delta ? 0 : bs->pdf;
        prev_p = v.p;
        d = bs->wi;
        if (micro)
            micro->origin = spawn_origin(micro->local, micro->frame.to_local(d));
        else
            o = spawn_origin(v, d);
        if (depth >= m_scene.rr_depth) {
            const float q = std::min(0.95f, beta.max_component());
            if (rng.uniform_float() >= q) break;
            beta /= q;
        }
    }
    return l;
}

bool PathTracer::visible(const HitPoint& v, const std::optional<MicroState>& micro,
                         const Vec3f& w, float distance) const {
    Point3f from = spawn_origin(v, w);
    if (micro) {
        // Through the yarns to the slab's face, then the macro scene from the cloth.
        const Vec3f wl = micro->frame.to_local(w);
        if (m_patches[std::size_t(micro->fabric)]->occluded(
                spawn_origin(micro->local, wl), wl))
            return false;
        from = spawn_origin(cloth_side(micro->frame, wl.z >= 0 ? 1.0f : -1.0f), w);
    }
    const float reach = std::isinf(distance)
                            ? float(Infinity)
                            : loom::distance(from, v.p + w * distance) * (1 - 1e-4f);
    return !m_accel.occluded(from, w, 0, reach);
}

RenderResult render(const Scene& scene, const RenderOptions& options) {
    const int spp = options.spp > 0 ? options.spp : scene.spp;
    require(spp >= 1 && spp <= (1 << 20), fmt::format("{} samples per pixel", spp),
            "render");
    const std::uint64_t seed = options.seed.value_or(scene.seed);
    const Camera camera(scene.camera);
    const PathTracer tracer(scene);
    const int w = scene.camera.width, h = scene.camera.height, tile = 16;
    const int tiles_x = (w + tile - 1) / tile, tiles_y = (h + tile - 1) / tile;
    RenderResult result;
    result.image = Image(w, h);
    result.tiles = tiles_x * tiles_y;
    std::vector<char> done(std::size_t(result.tiles), 0);
    Timer timer;
    {
        ProgressBar bar(options.progress ? "render" : "", std::uint64_t(result.tiles));
        parallel_for(std::uint64_t(result.tiles), [&](std::uint64_t index) {
            if (options.stop && options.stop->load(std::memory_order_relaxed)) return;
            const int tx = int(index % std::uint64_t(tiles_x)),
                      ty = int(index / std::uint64_t(tiles_x));
            for (int y = ty * tile; y < std::min(h, (ty + 1) * tile); ++y)
                for (int x = tx * tile; x < std::min(w, (tx + 1) * tile); ++x) {
                    Rng rng(seed, std::uint64_t(y) * std::uint64_t(w) + std::uint64_t(x));
                    RGB sum(0);
                    for (int s = 0; s < spp; ++s) {
                        const Point2f off = sample_pixel_filter(scene.camera.filter, rng);
                        Point3f o;
                        Vec3f d;
                        camera.generate({float(x) + off.x, float(y) + off.y}, &o, &d);
                        const RGB li = tracer.radiance(o, d, rng);
                        if (std::isfinite(li.max_component())) sum += li;
                    }
                    sum /= float(spp);
                    result.image(x, y) = Spectrum<float, 3>(sum[0], sum[1], sum[2]);
                }
            done[index] = 1;
            if (options.progress) bar.advance();
        });
    }
    for (char c : done) result.tiles_done += c;
    result.samples = std::uint64_t(spp) * std::uint64_t(w) * std::uint64_t(h)
                     * std::uint64_t(result.tiles_done) / std::uint64_t(result.tiles);
    result.seconds = timer.seconds();
    return result;
}

}  // namespace loom::render
