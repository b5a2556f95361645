#include <cmath>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/core/parallel.h>
#include <loom/core/progress.h>
#include <loom/core/timer.h>
#include <loom/render/camera.h>
#include <loom/render/path_tracer.h>

namespace loom::render {

namespace {

float power_heuristic(float a, float b) {
    const float a2 = a * a, b2 = b * b;
    return a2 + b2 > 0 ? a2 / (a2 + b2) : 0;
}

/// What the integrator needs to know about a hit point.
struct Vertex {
    Point3f p;
    ShadingFrame shading;
    Vec3f ng;          ///< unit geometric normal, on the side of the incoming ray
    float radius = 0;  ///< fibers: the curve radius at the hit
    const Material* material = nullptr;
};

/// \brief Where a ray leaving \p v along \p w starts, and how far it may go before it
/// counts as hitting anything (offsets, in ray units).
struct Spawn {
    Point3f origin;
    float tnear;
};

Spawn spawn(const Vertex& v, const Vec3f& w) {
    const float scale =
        1e-5f * std::max({1.0f, std::abs(v.p.x), std::abs(v.p.y), std::abs(v.p.z)});
    if (!v.shading.fiber) {
        const float side = dot(w, v.ng) >= 0 ? 1.0f : -1.0f;
        return {v.p + v.ng * (side * scale), 0};
    }
    // Off the fiber by a few float steps of the position, or a hundredth of the radius:
    // Embree's round-curve hits are accurate to a small fraction of the radius only.
    const float eps = 0.01f * v.radius + 0.1f * scale;
    const Vec3f n = v.ng;
    const float wn = dot(w, n);
    if (wn >= 0) return {v.p + n * eps, 0};
    // Through the fiber: skip the chord to its far wall (the cylinder of the local
    // radius), s = -2 r (n . w) / |w_perp|^2, then step a little beyond.
    const Vec3f t = v.shading.frame.x;
    const float wt = dot(w, t);
    const float perp2 = std::max(1e-8f, 1 - wt * wt);
    const float chord = -2 * v.radius * wn / perp2;
    return {v.p + w * (chord + eps), 0};
}

}  // namespace

PathTracer::PathTracer(const Scene& scene)
    : m_scene(scene), m_accel(scene), m_emitters(scene) {
    for (const Shape& s : scene.shapes)
        require(s.material >= 0 && s.material < int(scene.materials.size()),
                "a shape has no material", "scene");
}

RGB PathTracer::radiance(Point3f o, Vec3f d, Rng& rng) const {
    RGB l(0), beta(1);
    float tnear = 0;
    float prev_pdf = 0;  // the material pdf of the last bounce, 0 after a delta one
    Point3f prev_p = o;
    const int max_depth = m_scene.max_depth < 0 ? 1 << 30 : m_scene.max_depth;
    for (int depth = 1;; ++depth) {
        const std::optional<Hit> hit = m_accel.intersect(o, d, tnear, float(Infinity));
        if (!hit) {
            RGB le = m_emitters.environment(d);
            if (!le.is_black()) {
                const float w =
                    depth == 1 || prev_pdf == 0
                        ? 1.0f
                        : power_heuristic(prev_pdf, m_emitters.environment_pdf(d));
                l += beta * le * w;
            }
            break;
        }
        const Shape& shape = m_scene.shapes[std::size_t(hit->shape)];
        Vertex v;
        v.p = o + d * hit->t;
        v.material = &m_scene.materials[std::size_t(shape.material)];
        const Vec3f wo = -d;
        // Local geometry of the hit.
        if (const auto* mesh = std::get_if<TriangleMesh>(&shape.geometry)) {
            const Vec3f n = triangle_normal(*mesh, hit->prim);
            Vec3f ns = n;
            if (!mesh->normals.empty()) {
                const auto& tri = mesh->triangles[hit->prim];
                const float b1 = hit->u, b2 = hit->v, b0 = 1 - b1 - b2;
                auto nv = [&](int k) {
                    const auto& q = mesh->normals[tri[std::size_t(k)]];
                    return Vec3f(q.x, q.y, q.z);
                };
                ns = normalize(nv(0) * b0 + nv(1) * b1 + nv(2) * b2);
            }
            // Emission from the front side.
            if (shape.is_emitter() && dot(wo, n) > 0) {
                const float w =
                    depth == 1 || prev_pdf == 0
                        ? 1.0f
                        : power_heuristic(
                            prev_pdf, m_emitters.area_pdf(hit->shape, prev_p, v.p, n));
                l += beta * shape.emitted * w;
            }
            v.shading.frame = Frame<float>::from_z(ns);
            v.ng = dot(wo, n) >= 0 ? n : -n;
        } else if (const auto* sphere = std::get_if<Sphere>(&shape.geometry)) {
            const Point3f c(sphere->center.x, sphere->center.y, sphere->center.z);
            const Vec3f n = normalize(v.p - c);
            v.shading.frame = Frame<float>::from_z(n);
            v.ng = dot(wo, n) >= 0 ? n : -n;
        } else {
            const CurvePoint cp = m_accel.curve_point(hit->shape, hit->prim, hit->u);
            const Vec3f t = normalize(cp.tangent);
            Vec3f n = hit->ng - t * dot(hit->ng, t);
            if (dot(n, wo) < 0) n = -n;
            n = normalize(n);
            v.shading.frame = Frame<float>::from_xy(t, n);
            v.shading.fiber = true;
            v.ng = n;
            v.radius = cp.radius;
        }
        if (depth >= max_depth) break;

        // Next-event estimation.
        const Material& m = *v.material;
        if (!is_delta(m) && !m_emitters.empty()) {
            const float us = rng.uniform_float();
            const Point2f ul{rng.uniform_float(), rng.uniform_float()};
            if (auto e = m_emitters.sample(v.p, us, ul)) {
                const RGB f = eval(m, v.shading, wo, e->wi);
                if (!f.is_black()) {
                    const Spawn s = spawn(v, e->wi);
                    const float reach =
                        std::isinf(e->distance)
                            ? float(Infinity)
                            : distance(s.origin, v.p + e->wi * e->distance) * (1 - 1e-4f);
                    if (!m_accel.occluded(s.origin, e->wi, s.tnear, reach)) {
                        const float w =
                            e->delta
                                ? 1.0f
                                : power_heuristic(e->pdf, pdf(m, v.shading, wo, e->wi));
                        l += beta * f * e->radiance * (e->delta ? 1.0f : w / e->pdf);
                    }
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
        const Spawn s = spawn(v, bs->wi);
        o = s.origin;
        d = bs->wi;
        tnear = s.tnear;
        if (depth >= m_scene.rr_depth) {
            const float q = std::min(0.95f, beta.max_component());
            if (rng.uniform_float() >= q) break;
            beta /= q;
        }
    }
    return l;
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
