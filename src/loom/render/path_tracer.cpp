#include <cmath>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/core/parallel.h>
#include <loom/core/progress.h>
#include <loom/core/timer.h>
#include <loom/render/camera.h>
#include <loom/render/hit_point.h>
#include <loom/render/path_tracer.h>

namespace loom::render {

namespace {

float power_heuristic(float a, float b) {
    const float a2 = a * a, b2 = b * b;
    return a2 + b2 > 0 ? a2 / (a2 + b2) : 0;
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
    float prev_pdf = 0;  // the material pdf of the last bounce, 0 after a delta one
    Point3f prev_p = o;
    const int max_depth = m_scene.max_depth < 0 ? 1 << 30 : m_scene.max_depth;
    for (int depth = 1;; ++depth) {
        const std::optional<Hit> hit = m_accel.intersect(o, d, 0, float(Infinity));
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
        const HitPoint v = make_hit_point(m_scene, m_accel, *hit, o, d);
        const Vec3f wo = -d;
        // Emission from the front side of an emitting mesh.
        if (shape.is_emitter() && dot(wo, v.front) > 0) {
            const float w =
                depth == 1 || prev_pdf == 0
                    ? 1.0f
                    : power_heuristic(
                        prev_pdf, m_emitters.area_pdf(hit->shape, prev_p, v.p, v.front));
            l += beta * shape.emitted * w;
        }
        if (depth >= max_depth) break;

        // Next-event estimation.
        const Material& m = m_scene.materials[std::size_t(shape.material)];
        if (!is_delta(m) && !m_emitters.empty()) {
            const float us = rng.uniform_float();
            const Point2f ul{rng.uniform_float(), rng.uniform_float()};
            if (auto e = m_emitters.sample(v.p, us, ul)) {
                const RGB f = eval(m, v.shading, wo, e->wi);
                if (!f.is_black()) {
                    const Point3f from = spawn_origin(v, e->wi);
                    const float reach =
                        std::isinf(e->distance)
                            ? float(Infinity)
                            : distance(from, v.p + e->wi * e->distance) * (1 - 1e-4f);
                    if (!m_accel.occluded(from, e->wi, 0, reach)) {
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
        o = spawn_origin(v, bs->wi);
        d = bs->wi;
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
