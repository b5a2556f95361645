#include <cmath>
#include <numeric>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/core/parallel.h>
#include <loom/core/rng.h>
#include <loom/fiber/fiber_frame.h>
#include <loom/inverse/replay.h>
#include <loom/math/sampling.h>
#include <loom/render/camera.h>
#include <loom/render/emitters.h>
#include <loom/render/hit_point.h>

namespace loom::inverse {

namespace {

/// The photo's scene for tracing: the thread (shape 0) and the area lights.
render::Scene photo_scene(const Capture& capture, const Photo& photo) {
    render::Scene s;
    s.camera = photo.camera;
    s.materials.push_back(render::Diffuse{});  // unused: the thread is shaded here
    s.shapes.push_back({capture.thread, 0, RGB(0)});
    for (const render::Shape& e : photo.emitters) {
        s.shapes.push_back(e);
        s.shapes.back().material = 0;
    }
    s.lights = photo.lights;
    return s;
}

/// The records of one camera sample whose ray \p d hit the thread at \p v.
struct PathRecorder {
    const render::Scene& scene;
    const render::Accel& accel;
    const render::Emitters& emitters;
    const fiber::Bcsdf& proposal;
    int lights, vertices, spp;

    /// The bounce proposal's density at \p wi (fiber frame).
    float proposal_pdf(float h, const Vec3f& wo, const Vec3f& wi) const {
        return 0.5f * fiber::pdf(proposal, h, wo, wi)
               + 0.5f * uniform_sphere_pdf<float>();
    }

    void record(render::HitPoint v, Vec3f d, std::uint32_t pixel, Rng& rng,
                std::vector<ReplayRecord>& out) const {
        for (int k = 0; k < vertices; ++k) {
            const Vec3f wo = v.shading.frame.to_local(-d);
            const float h = fiber::offset_h(wo);
            // The lights at infinity are reached both by light samples and by the
            // bounce: their records are weighted by the power heuristic over the two
            // (parameter-independent) densities, the light samples' summed over the
            // lights at infinity. At the last vertex light samples alone count.
            const bool bounce = k + 1 < vertices;
            // Every emitter once (one sample each), with its selection undone.
            for (int e = 0; e < lights; ++e) {
                const float select = (float(e) + rng.uniform_float()) / float(lights);
                const Point2f u{rng.uniform_float(), rng.uniform_float()};
                const std::optional<render::EmitterSample> l =
                    emitters.sample(v.p, select, u);
                if (!l) continue;
                const Point3f from = render::spawn_origin(v, l->wi);
                const bool at_infinity = std::isinf(l->distance);
                const float reach =
                    at_infinity ? float(Infinity)
                                : distance(from, v.p + l->wi * l->distance) * 0.9999f;
                if (accel.occluded(from, l->wi, 0, reach)) continue;
                const Vec3f wi = v.shading.frame.to_local(l->wi);
                // EmitterSample folds 1 / (selection probability) into pdf (or, for
                // delta lights, into the radiance); every emitter is taken here.
                RGB li;
                if (l->delta) {
                    li = l->radiance / float(lights);
                } else if (at_infinity && bounce) {
                    const float pl = emitters.environment_pdf(l->wi) * float(lights),
                                q = proposal_pdf(h, wo, wi);
                    li = l->radiance * (power_heuristic(pl, q) / pl);
                } else {
                    li = l->radiance / (l->pdf * float(lights));
                }
                out.push_back({ReplayRecord::Kind::Light, std::uint8_t(k), pixel, h, wo,
                               wi, li / float(spp)});
            }
            if (!bounce) return;
            // The bounce: half the time from the proposal BCSDF, else uniform.
            const float uc = rng.uniform_float();
            const Point2f u{rng.uniform_float(), rng.uniform_float()};
            Vec3f wi;
            if (rng.uniform_float() < 0.5f) {
                const auto s = fiber::sample(proposal, h, wo, uc, u);
                if (!s) return;
                wi = s->wi;
            } else {
                wi = sample_uniform_sphere(u);
            }
            const float q = proposal_pdf(h, wo, wi);
            if (!(q > 0) || !std::isfinite(q)) return;
            const Vec3f dw = v.shading.frame.to_world(wi);
            const Point3f from = render::spawn_origin(v, dw);
            const std::optional<render::Hit> hit =
                accel.intersect(from, dw, 0, float(Infinity));
            if (!hit) {  // the sky, the light samples' partner in the power heuristic
                const RGB sky = emitters.environment(dw);
                if (sky.is_black()) return;
                const float pl = emitters.environment_pdf(dw) * float(lights);
                out.push_back({ReplayRecord::Kind::Light, std::uint8_t(k), pixel, h, wo,
                               wi, sky * (power_heuristic(q, pl) / q) / float(spp)});
                return;
            }
            if (hit->shape != 0) return;  // area lights are reached by light samples
            out.push_back({ReplayRecord::Kind::Bounce, std::uint8_t(k), pixel, h, wo, wi,
                           RGB(1 / q)});
            v = render::make_hit_point(scene, accel, *hit, from, dw);
            d = dw;
        }
    }
};

}  // namespace

ReplayImage detail::record_photo(const Capture& capture, const Photo& photo,
                                 const fiber::Bcsdf& proposal,
                                 const ReplaySettings& settings) {
    const int spp = settings.spp, downsample = settings.downsample;
    require(spp >= 1 && spp <= 4096 && downsample >= 1 && downsample <= 64,
            "replay: spp must be in [1, 4096] and the downsampling in [1, 64]", "invert");
    require(settings.vertices >= 1 && settings.vertices <= k_max_replay_vertices,
            fmt::format("replay: vertices must be in [1, {}]", k_max_replay_vertices),
            "invert");
    const render::Scene scene = photo_scene(capture, photo);
    const render::Camera camera(scene.camera);
    const render::Accel accel(scene);
    const render::Emitters emitters(scene);
    const PathRecorder recorder{scene,
                                accel,
                                emitters,
                                proposal,
                                int(scene.lights.size()) + int(photo.emitters.size()),
                                settings.vertices,
                                spp};
    // A rendered pixel is the mean of downsample^2 photo pixels, each with the photo's
    // own pixel filter. Its samples are stratified over that square (a Latin hypercube:
    // much of a thread pixel's variance is where in the footprint the ray lands); each
    // sample's stratum picks the photo pixel and the place within it.
    const int w = std::max(1, scene.camera.width / downsample),
              h = std::max(1, scene.camera.height / downsample);
    ReplayImage out;
    out.width = w;
    out.height = h;
    out.vertices = settings.vertices;
    out.background.assign(std::size_t(w) * std::size_t(h), RGB(0));
    // Rows in parallel, each with its own records, joined in row order.
    std::vector<std::vector<ReplayRecord>> rows(static_cast<std::size_t>(h));
    parallel_for(std::uint64_t(h), [&](std::uint64_t y) {
        std::vector<int> strata(static_cast<std::size_t>(spp));
        for (int x = 0; x < w; ++x) {
            const std::uint32_t pixel =
                std::uint32_t(y) * std::uint32_t(w) + std::uint32_t(x);
            Rng rng(settings.seed, pixel);
            std::iota(strata.begin(), strata.end(), 0);
            for (int s = spp - 1; s > 0; --s)
                std::swap(strata[std::size_t(s)],
                          strata[rng.uniform_below(std::uint32_t(s + 1))]);
            for (int s = 0; s < spp; ++s) {
                // The sample's place in the square of photo pixels, in photo pixels.
                const float scale = float(downsample) / float(spp);
                const float px = scale * (float(s) + rng.uniform_float()),
                            py = scale
                                 * (float(strata[std::size_t(s)]) + rng.uniform_float());
                const float ix = std::min(std::floor(px), float(downsample - 1)),
                            iy = std::min(std::floor(py), float(downsample - 1));
                const Point2f off =
                    render::sample_pixel_filter(scene.camera.filter,
                                                {std::min(px - ix, 0x1.fffffep-1f),
                                                 std::min(py - iy, 0x1.fffffep-1f)},
                                                rng);
                Point3f o;
                Vec3f d;
                camera.generate({float(x * downsample) + ix + off.x,
                                 float(y * downsample) + iy + off.y},
                                &o, &d);
                const std::optional<render::Hit> hit =
                    accel.intersect(o, d, 0, float(Infinity));
                if (!hit) {
                    out.background[pixel] += emitters.environment(d) / float(spp);
                } else if (hit->shape != 0) {  // an area light seen directly
                    const render::Shape& e = scene.shapes[std::size_t(hit->shape)];
                    const auto& mesh = std::get<render::TriangleMesh>(e.geometry);
                    if (dot(d, render::triangle_normal(mesh, hit->prim)) < 0)
                        out.background[pixel] += e.emitted / float(spp);
                } else {
                    recorder.record(render::make_hit_point(scene, accel, *hit, o, d), d,
                                    pixel, rng, rows[y]);
                }
            }
        }
    });
    for (auto& row : rows) out.records.insert(out.records.end(), row.begin(), row.end());
    return out;
}

}  // namespace loom::inverse
