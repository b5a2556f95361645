#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/core/rng.h>
#include <loom/fiber/fiber_frame.h>
#include <loom/inverse/replay.h>
#include <loom/math/sampling.h>
#include <loom/render/camera.h>
#include <loom/render/direct_lighting.h>
#include <loom/render/pixel_loop.h>
#include <loom/render/two_scale_walk.h>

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

/// \brief The recording side of the path tracer's kernel for one photo: the records of a
/// camera sample, from the vertices of the two-scale walk (the thread is shape 0) and the
/// light samples of DirectLighting; bounce directions from the proposal, whose density
/// the records divide by.
struct PathRecorder {
    const render::TwoScaleWalk& walk;
    const render::DirectLighting& lights;
    const fiber::Bcsdf& proposal;
    int emitters, vertices, spp;

    /// The bounce proposal's density at \p wi (fiber frame).
    float proposal_pdf(float h, const Vec3f& wo, const Vec3f& wi) const {
        return 0.5f * fiber::pdf(proposal, h, wo, wi)
               + 0.5f * uniform_sphere_pdf<float>();
    }

    /// A bounce direction (fiber frame): half the time from the proposal BCSDF, else
    /// uniform.
    std::optional<Vec3f> propose(float h, const Vec3f& wo, Rng& rng) const {
        const float uc = rng.uniform_float();
        const Point2f u{rng.uniform_float(), rng.uniform_float()};
        if (rng.uniform_float() < 0.5f) {
            const auto s = fiber::sample(proposal, h, wo, uc, u);
            if (!s) return std::nullopt;
            return s->wi;
        }
        return sample_uniform_sphere(u);
    }

    /// The records of the camera ray \p ray of \p pixel, or its light in \p background
    /// where it does not reach the thread.
    void record(render::WalkRay ray, std::uint32_t pixel, Rng& rng, RGB& background,
                std::vector<ReplayRecord>& out) const {
        render::PathVertex v = walk.next(ray);
        if (v.kind == render::PathVertex::Kind::Escaped) {
            background += lights.emitters().environment(ray.d) / float(spp);
            return;
        }
        if (v.shape != 0) {  // an area light seen directly
            if (dot(ray.d, v.point.front) < 0)
                background +=
                    walk.scene().shapes[std::size_t(v.shape)].emitted / float(spp);
            return;
        }
        for (int k = 0; k < vertices; ++k) {
            const Vec3f wo = v.point.shading.frame.to_local(-ray.d);
            const float h = fiber::offset_h(wo);
            // The lights at infinity are reached both by light samples and by the
            // bounce: their records are weighted by the power heuristic over the two
            // (parameter-independent) densities, the light samples' summed over the
            // lights at infinity. At the last vertex light samples alone count.
            const bool bounce = k + 1 < vertices;
            // Every emitter once (one sample each), with its selection undone.
            for (int e = 0; e < emitters; ++e) {
                const float select = (float(e) + rng.uniform_float()) / float(emitters);
                const Point2f u{rng.uniform_float(), rng.uniform_float()};
                const std::optional<render::EmitterSample> l =
                    lights.sample_visible(ray, v.point, select, u);
                if (!l) continue;
                const Vec3f wi = v.point.shading.frame.to_local(l->wi);
                // EmitterSample folds 1 / (selection probability) into pdf (or, for
                // delta lights, into the radiance); every emitter is taken here.
                RGB li;
                if (l->delta) {
                    li = l->radiance / float(emitters);
                } else if (std::isinf(l->distance) && bounce) {
                    li = l->radiance
                         * render::mis_weight_over_pdf(
                             lights.emitters().environment_pdf(l->wi) * float(emitters),
                             proposal_pdf(h, wo, wi));
                } else {
                    li = l->radiance / (l->pdf * float(emitters));
                }
                out.push_back({ReplayRecord::Kind::Light, std::uint8_t(k), pixel, h, wo,
                               wi, li / float(spp)});
            }
            if (!bounce) return;
            const std::optional<Vec3f> wi = propose(h, wo, rng);
            if (!wi) return;
            const float q = proposal_pdf(h, wo, *wi);
            if (!(q > 0) || !std::isfinite(q)) return;
            walk.spawn(ray, v.point, v.point.shading.frame.to_world(*wi));
            v = walk.next(ray);
            if (v.kind == render::PathVertex::Kind::Escaped) {
                // The sky, the light samples' partner in the power heuristic.
                const RGB sky = lights.emitters().environment(ray.d);
                if (sky.is_black()) return;
                const float pl =
                    lights.emitters().environment_pdf(ray.d) * float(emitters);
                out.push_back({ReplayRecord::Kind::Light, std::uint8_t(k), pixel, h, wo,
                               *wi,
                               sky * render::mis_weight_over_pdf(q, pl) / float(spp)});
                return;
            }
            if (v.shape != 0) return;  // area lights are reached by light samples
            out.push_back({ReplayRecord::Kind::Bounce, std::uint8_t(k), pixel, h, wo, *wi,
                           RGB(1 / q)});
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
    const render::TwoScaleWalk walk(scene);
    const render::DirectLighting lights(scene, walk);
    const PathRecorder recorder{walk,
                                lights,
                                proposal,
                                int(scene.lights.size()) + int(photo.emitters.size()),
                                settings.vertices,
                                spp};
    // A rendered pixel is the mean of downsample^2 photo pixels, each with the photo's
    // own pixel filter. Its samples are stratified over that square (a Latin hypercube:
    // much of a thread pixel's variance is where in the footprint the ray lands); each
    // sample's stratum picks the photo pixel and the place within it.
    const render::PixelLoop loop{std::max(1, scene.camera.width / downsample),
                                 std::max(1, scene.camera.height / downsample),
                                 settings.seed, "", nullptr};
    ReplayImage out;
    out.width = loop.width;
    out.height = loop.height;
    out.vertices = settings.vertices;
    out.background.assign(std::size_t(out.width) * std::size_t(out.height), RGB(0));
    // Each tile's records, joined in tile order (a pixel's records stay in order).
    std::vector<std::vector<ReplayRecord>> tiles(std::size_t(loop.tiles()));
    loop.run([&](int tile, int x, int y, Rng& rng) {
        const std::uint32_t pixel =
            std::uint32_t(y) * std::uint32_t(out.width) + std::uint32_t(x);
        std::vector<int> strata(static_cast<std::size_t>(spp));
        std::iota(strata.begin(), strata.end(), 0);
        for (int s = spp - 1; s > 0; --s)
            std::swap(strata[std::size_t(s)],
                      strata[rng.uniform_below(std::uint32_t(s + 1))]);
        for (int s = 0; s < spp; ++s) {
            // The sample's place in the square of photo pixels, in photo pixels.
            const float scale = float(downsample) / float(spp);
            const float px = scale * (float(s) + rng.uniform_float()),
                        py =
                            scale * (float(strata[std::size_t(s)]) + rng.uniform_float());
            const float ix = std::min(std::floor(px), float(downsample - 1)),
                        iy = std::min(std::floor(py), float(downsample - 1));
            const Point2f off = render::sample_pixel_filter(
                scene.camera.filter,
                {std::min(px - ix, 0x1.fffffep-1f), std::min(py - iy, 0x1.fffffep-1f)},
                rng);
            render::WalkRay ray;
            camera.generate(
                {float(x * downsample) + ix + off.x, float(y * downsample) + iy + off.y},
                &ray.o, &ray.d);
            recorder.record(ray, pixel, rng, out.background[pixel],
                            tiles[std::size_t(tile)]);
        }
    });
    for (auto& t : tiles) out.records.insert(out.records.end(), t.begin(), t.end());
    return out;
}

}  // namespace loom::inverse
