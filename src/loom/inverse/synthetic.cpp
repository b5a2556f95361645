#include <cmath>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/inverse/replay.h>
#include <loom/inverse/synthetic.h>
#include <loom/render/camera.h>
#include <loom/render/path_tracer.h>

namespace loom::inverse {

namespace {

/// A point at \p distance from the origin in direction (azimuth, tilt) about the x axis.
Eigen::Vector3d around_thread(double azimuth, double tilt, double distance) {
    return distance
           * Eigen::Vector3d(std::sin(tilt), std::cos(tilt) * std::sin(azimuth),
                             std::cos(tilt) * std::cos(azimuth));
}

struct View {
    const char* name;
    double camera_azimuth, camera_tilt, light_azimuth, light_tilt;
};

/// The photos of \p views, \p size pixels square, as synthetic_views() describes them.
std::vector<Photo> photos_of(std::span<const View> views, int size) {
    std::vector<Photo> photos;
    for (const View& v : views) {
        Photo p;
        p.name = v.name;
        const Eigen::Vector3d origin =
            around_thread(v.camera_azimuth, v.camera_tilt, 2.5);
        const Eigen::Vector3d up(0, std::cos(v.camera_azimuth),
                                 -std::sin(v.camera_azimuth));
        p.camera.to_world = render::look_at(origin, Eigen::Vector3d::Zero(), up);
        p.camera.fov_deg = 14;
        p.camera.width = p.camera.height = size;
        const Eigen::Vector3d light = around_thread(v.light_azimuth, v.light_tilt, 3.5);
        p.lights = {render::PointLight{
                        {float(light.x()), float(light.y()), float(light.z())}, RGB(16)},
                    render::ConstantLight{RGB(0.03f)}};
        photos.push_back(std::move(p));
    }
    return photos;
}

/// validation_views() in order: the first four always trained on, `backlit` in one of
/// the splits, the last two always held out (validation_capture()).
constexpr View k_validation_views[] = {{"front", 0, 0, 0.35, 0.25},
                                       {"top", 0, 0, PiOver2, 0.25},
                                       {"bottom", 0, 0, -PiOver2, 0.25},
                                       {"side", 0, 0, 0.3, 1.0},
                                       {"backlit", 0, 0, Pi - 0.35, -0.25},
                                       {"oblique", 0.5, 0.5, -0.7, -0.4},
                                       {"back-oblique", -0.3, -0.4, Pi + 0.4, 0.35}};

}  // namespace

StraightThread synthetic_thread() {
    StraightThread t;
    t.start = {-1.5, 0, 0};
    t.end = {1.5, 0, 0};
    t.thread_radius = 0.12;
    t.pitch = 0.5;
    return t;
}

std::vector<Photo> synthetic_views(int size, bool held_out) {
    static constexpr View training[] = {
        {"front", 0, 0, 0.5, 0.3},     {"left", -0.6, 0, 0.5, 0.3},
        {"right", 0.6, 0, 0.5, 0.3},   {"below", 2.4, 0.6, 0.5, 0.3},
        {"oblique", 0, 0.7, 0.5, 0.3}, {"backlit", 0, 0, Pi - 0.4, -0.2}};
    static constexpr View unseen[] = {{"side-oblique", 1.2, 0.45, -0.8, 0.5},
                                      {"back-oblique", 0.3, -0.5, Pi, 0.3}};
    return photos_of(
        held_out ? std::span<const View>(unseen) : std::span<const View>(training), size);
}

Capture synthetic_capture(int size, bool held_out) {
    const StraightThread t = synthetic_thread();
    Capture c;
    c.thread = straight_thread_curves(t);
    c.thread_radius = t.thread_radius;
    c.photos = synthetic_views(size, held_out);
    return c;
}

StraightThread single_fiber(double radius) {
    StraightThread t = synthetic_thread();
    t.thread_radius = radius;
    t.plies = 1;
    t.pitch = distance(t.start, t.end);  // one "turn": the fewest control points
    return t;
}

std::vector<Photo> validation_views(int size) {
    return photos_of(k_validation_views, size);
}

ValidationCapture validation_capture(const StraightThread& thread, int size,
                                     bool train_backlit) {
    ValidationCapture v;
    v.training.thread = v.heldout.thread = straight_thread_curves(thread);
    v.training.thread_radius = v.heldout.thread_radius = thread.thread_radius;
    for (Photo& p : validation_views(size)) {
        const bool trained = p.name == "front" || p.name == "top" || p.name == "bottom"
                             || p.name == "side"
                             || (train_backlit && p.name == "backlit");
        (trained ? v.training : v.heldout).photos.push_back(std::move(p));
    }
    return v;
}

void render_photos(Capture& capture, const render::Material& thread, int spp,
                   std::uint64_t seed, int max_depth) {
    render::Scene s;
    s.materials.push_back(thread);
    s.shapes.push_back({capture.thread, 0, RGB(0)});
    s.spp = spp;
    s.max_depth = max_depth;
    for (std::size_t k = 0; k < capture.photos.size(); ++k) {
        Photo& p = capture.photos[k];
        s.camera = p.camera;
        s.lights = p.lights;
        p.image = render::render(s, {.seed = seed + k, .progress = false}).image;
    }
}

double appearance_difference(const Capture& capture, const Photo& photo,
                             const fiber::ThreadParams<double, 3>& a,
                             const fiber::ThreadParams<double, 3>& b, int spp,
                             std::uint64_t seed) {
    const ReplayImage r = record_photo(
        capture, photo, b, {.spp = spp, .seed = seed, .vertices = k_max_replay_vertices});
    const std::vector<Spectrum<double, 3>> ia = replay(r,
                                                       fiber::ThreadBcsdf<double, 3>(a)),
                                           ib = replay(r,
                                                       fiber::ThreadBcsdf<double, 3>(b));
    std::vector<bool> thread(ia.size(), false);  // pixels that see the thread
    for (const ReplayRecord& rec : r.records) thread[rec.pixel] = true;
    double diff = 0, norm = 0;
    for (std::size_t i = 0; i < ia.size(); ++i)
        for (int c = 0; c < 3 && thread[i]; ++c) {
            diff += sqr(ia[i][c] - ib[i][c]);
            norm += sqr(ib[i][c]);
        }
    return norm > 0 ? std::sqrt(diff / norm) : 0.0;
}

std::vector<bool> thread_pixels(const Capture& capture, const Photo& photo,
                                int downsample, int spp) {
    const ReplayImage r =
        record_photo(capture, photo, fiber::ThreadParams<double, 3>{},
                     {.spp = spp, .downsample = downsample, .vertices = 1});
    std::vector<bool> seen(r.background.size(), false);
    for (const ReplayRecord& rec : r.records) seen[rec.pixel] = true;
    return seen;
}

render::Image box_filtered(const render::Image& image, int factor) {
    require(factor >= 1 && image.width % factor == 0 && image.height % factor == 0,
            fmt::format("cannot box-filter a {}x{} image by {}", image.width,
                        image.height, factor),
            "validation");
    render::Image out(image.width / factor, image.height / factor);
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x)
            out(x / factor, y / factor) += image(x, y) / float(factor * factor);
    return out;
}

double relative_rms(const render::Image& a, const render::Image& b,
                    const std::vector<bool>& pixels) {
    require(a.width == b.width && a.height == b.height
                && (pixels.empty() || pixels.size() == b.pixels.size()),
            fmt::format("relative RMS of a {}x{} image, a {}x{} one and a mask of {} "
                        "pixels",
                        a.width, a.height, b.width, b.height, pixels.size()),
            "validation");
    double diff = 0, norm = 0;
    for (std::size_t i = 0; i < b.pixels.size(); ++i)
        for (int c = 0; c < 3 && (pixels.empty() || pixels[i]); ++c) {
            diff += sqr(double(a.pixels[i][c]) - double(b.pixels[i][c]));
            norm += sqr(double(b.pixels[i][c]));
        }
    return norm > 0 ? std::sqrt(diff / norm) : 0.0;
}

std::vector<double> photo_differences(const Capture& photos, const Capture& renders,
                                      int downsample) {
    require(photos.photos.size() == renders.photos.size(),
            fmt::format("{} photos compared with {} renders", photos.photos.size(),
                        renders.photos.size()),
            "validation");
    std::vector<double> d;
    for (std::size_t k = 0; k < photos.photos.size(); ++k)
        d.push_back(relative_rms(box_filtered(photos.photos[k].image, downsample),
                                 box_filtered(renders.photos[k].image, downsample),
                                 thread_pixels(photos, photos.photos[k], downsample)));
    return d;
}

}  // namespace loom::inverse
