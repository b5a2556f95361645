#include <cmath>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/core/timer.h>
#include <loom/render/camera.h>
#include <loom/render/path_tracer.h>
#include <loom/render/pixel_loop.h>

namespace loom::render {

PathTracer::PathTracer(const Scene& scene) : m_walk(scene), m_lights(scene, m_walk) {}

RGB PathTracer::radiance(Point3f o, Vec3f d, Rng& rng) const {
    const Scene& scene = m_walk.scene();
    RGB l(0), beta(1);
    float prev_pdf = 0;  // the material pdf of the last bounce, 0 after a delta one
    Point3f prev_p = o;
    WalkRay ray{o, d, std::nullopt};
    const int max_depth = scene.max_depth < 0 ? 1 << 30 : scene.max_depth;
    for (int depth = 1;; ++depth) {
        const PathVertex v = m_walk.next(ray);
        if (v.kind == PathVertex::Kind::Lost) break;
        if (v.kind == PathVertex::Kind::Escaped) {
            const RGB le = m_lights.emitters().environment(ray.d);
            if (!le.is_black())
                l += beta * le * m_lights.environment_weight(ray.d, prev_pdf);
            break;
        }
        // Emission from the front side of an emitting mesh.
        if (v.kind == PathVertex::Kind::Surface
            && scene.shapes[std::size_t(v.shape)].is_emitter()
            && dot(-ray.d, v.point.front) > 0)
            l += beta * scene.shapes[std::size_t(v.shape)].emitted
                 * m_lights.area_weight(v.shape, prev_p, v.point, prev_pdf);
        if (depth >= max_depth) break;
        const Vec3f wo = -ray.d;
        l += m_lights.estimate(ray, v.point, *v.material, wo, beta, rng);

        // Continue the path by sampling the material.
        const float uc = rng.uniform_float();
        const Point2f u{rng.uniform_float(), rng.uniform_float()};
        const std::optional<MaterialSample> bs =
            sample(*v.material, v.point.shading, wo, uc, u);
        if (!bs) break;
        beta *= bs->weight;
        if (!std::isfinite(beta.max_component()) || beta.is_black()) break;
        prev_pdf = bs->delta ? 0 : bs->pdf;
        prev_p = v.point.p;
        m_walk.spawn(ray, v.point, bs->wi);
        if (depth >= scene.rr_depth) {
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
    const Camera camera(scene.camera);
    const PathTracer tracer(scene);
    const PixelLoop loop{scene.camera.width, scene.camera.height,
                         options.seed.value_or(scene.seed),
                         options.progress ? "render" : "", options.stop};
    RenderResult result;
    result.image = Image(loop.width, loop.height);
    result.tiles = loop.tiles();
    Timer timer;
    result.tiles_done = loop.run([&](int, int x, int y, Rng& rng) {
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
    });
    result.samples = std::uint64_t(spp) * std::uint64_t(loop.width)
                     * std::uint64_t(loop.height) * std::uint64_t(result.tiles_done)
                     / std::uint64_t(result.tiles);
    result.seconds = timer.seconds();
    return result;
}

}  // namespace loom::render
