#include <cmath>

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
render::Scene photo_scene(const Capture& capture, const Photo& photo, int downsample) {
    render::Scene s;
    s.camera = photo.camera;
    s.camera.width = std::max(1, photo.camera.width / downsample);
    s.camera.height = std::max(1, photo.camera.height / downsample);
    s.materials.push_back(render::Diffuse{});  // unused: the thread is shaded here
    s.shapes.push_back({capture.thread, 0, RGB(0)});
    for (const render::Shape& e : photo.emitters) {
        s.shapes.push_back(e);
        s.shapes.back().material = 0;
    }
    s.lights = photo.lights;
    return s;
}

/// The records of one camera sample that hit the thread at \p first.
struct PathRecorder {
    const render::Scene& scene;
    const render::Accel& accel;
    const render::Emitters& emitters;
    const fiber::ThreadBcsdf<Float, 3>& proposal;
    int lights, vertices, spp;

    void record(render::HitPoint v, Vec3f d, std::uint32_t pixel, Rng& rng,
                std::vector<ReplayRecord>& out) const {
        for (int k = 0; k < vertices; ++k) {
            const Vec3f wo = v.shading.frame.to_local(-d);
            const float h = fiber::offset_h(wo);
            // Every emitter once (one sample each), with its selection undone.
            for (int e = 0; e < lights; ++e) {
                const float select = (float(e) + rng.uniform_float()) / float(lights);
                const Point2f u{rng.uniform_float(), rng.uniform_float()};
                const std::optional<render::EmitterSample> l =
                    emitters.sample(v.p, select, u);
                if (!l) continue;
                const Point3f from = render::spawn_origin(v, l->wi);
                const float reach =
                    std::isinf(l->distance)
                        ? float(Infinity)
                        : distance(from, v.p + l->wi * l->distance) * 0.9999f;
                if (accel.occluded(from, l->wi, 0, reach)) continue;
                // EmitterSample folds 1 / (selection probability) into pdf (or, for
                // delta lights, into the radiance); every emitter is taken here.
                const RGB li = l->delta ? l->radiance / float(lights)
                                        : l->radiance / (l->pdf * float(lights));
                out.push_back({ReplayRecord::Kind::Light, std::uint8_t(k), pixel, h, wo,
                               v.shading.frame.to_local(l->wi), li / float(spp)});
            }
            if (k + 1 == vertices) return;
            // The bounce: half the time from the proposal BCSDF, else uniform.
            const float uc = rng.uniform_float();
            const Point2f u{rng.uniform_float(), rng.uniform_float()};
            Vec3f wi;
            if (rng.uniform_float() < 0.5f) {
                const auto s = proposal.sample(h, wo, uc, u);
                if (!s) return;
                wi = s->wi;
            } else {
                wi = sample_uniform_sphere(u);
            }
            const float density =
                0.5f * proposal.pdf(h, wo, wi) + 0.5f * uniform_sphere_pdf<float>();
            if (!(density > 0) || !std::isfinite(density)) return;
            out.push_back({ReplayRecord::Kind::Bounce, std::uint8_t(k), pixel, h, wo, wi,
                           RGB(1 / density)});
            const Vec3f dw = v.shading.frame.to_world(wi);
            const Point3f from = render::spawn_origin(v, dw);
            const std::optional<render::Hit> hit =
                accel.intersect(from, dw, 0, float(Infinity));
            if (!hit || hit->shape != 0) return;  // the lights are reached by NEE
            v = render::make_hit_point(scene, accel, *hit, from, dw);
            d = dw;
        }
    }
};

}  // namespace

ReplayImage record_photo(const Capture& capture, const Photo& photo,
                         const fiber::ThreadParams<double, 3>& proposal,
                         const ReplaySettings& settings) {
    const int spp = settings.spp, downsample = settings.downsample;
    require(spp >= 1 && spp <= 4096 && downsample >= 1 && downsample <= 64,
            "replay: spp must be in [1, 4096] and the downsampling in [1, 64]", "invert");
    require(settings.vertices >= 1 && settings.vertices <= k_max_replay_vertices,
            fmt::format("replay: vertices must be in [1, {}]", k_max_replay_vertices),
            "invert");
    const render::Scene scene = photo_scene(capture, photo, downsample);
    const render::Camera camera(scene.camera);
    const render::Accel accel(scene);
    const render::Emitters emitters(scene);
    const fiber::ThreadBcsdf<Float, 3> proposal_bcsdf(
        fiber::cast_params<Float>(proposal));
    const PathRecorder recorder{scene,
                                accel,
                                emitters,
                                proposal_bcsdf,
                                int(scene.lights.size()) + int(photo.emitters.size()),
                                settings.vertices,
                                spp};
    const int w = scene.camera.width, h = scene.camera.height;
    ReplayImage out;
    out.width = w;
    out.height = h;
    out.vertices = settings.vertices;
    out.background.assign(std::size_t(w) * std::size_t(h), RGB(0));
    // Rows in parallel, each with its own records, joined in row order.
    std::vector<std::vector<ReplayRecord>> rows(static_cast<std::size_t>(h));
    parallel_for(std::uint64_t(h), [&](std::uint64_t y) {
        for (int x = 0; x < w; ++x) {
            const std::uint32_t pixel =
                std::uint32_t(y) * std::uint32_t(w) + std::uint32_t(x);
            Rng rng(settings.seed, pixel);
            for (int s = 0; s < spp; ++s) {
                const Point2f off = render::sample_pixel_filter(scene.camera.filter, rng);
                Point3f o;
                Vec3f d;
                camera.generate({float(x) + off.x, float(y) + off.y}, &o, &d);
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
