#pragma once

#include <cstdint>
#include <vector>

#include <loom/fiber/thread.h>
#include <loom/inverse/capture.h>
#include <loom/render/material.h>

namespace loom::inverse {

/// \brief The thread of Loom's synthetic captures: 2 plies, radius 0.12, one turn per 0.5
/// of length, along x from -1.5 to 1.5 (the units of the photos' scene).
StraightThread synthetic_thread();

/// \brief The views of a synthetic capture, \p size pixels square, images left empty. A
/// camera 2.5 away looks at the thread's middle from azimuth phi about its axis (0: from
/// +z) and tilt tau along it; a point light and a dim sky light it. The training views
/// (front, left, right, below, oblique, backlit) mix front, side and back lighting, each
/// at two longitudinal angles (light through the thread at an angle is what tells
/// absorption from the transmitted lobe's energy); the held-out views (side-oblique,
/// back-oblique) are seen from and lit from directions none of those has.
std::vector<Photo> synthetic_views(int size, bool held_out);

/// The capture of synthetic_thread() in synthetic_views(\p size, \p held_out).
Capture synthetic_capture(int size, bool held_out);

/// \brief A single straight fiber of radius \p radius along x from -1.5 to 1.5: a
/// StraightThread of one ply filling the thread (straight_thread_curves() puts its one
/// curve on the axis), so that a Chiang fiber rendered on it is exactly one fiber.
StraightThread single_fiber(double radius = 0.12);

/// \brief The validation views of issue 19, \p size pixels square, images left empty:
/// what a user photographs with one point light per photo (and the dim sky light of
/// synthetic_views()), framed as synthetic_views() frames a thread along x through the
/// origin. In order:
///   - `front`, `top`, `bottom`, `side`: the camera in front (+z), lit from near the
///     camera (20 degrees around the thread's axis, 14 along it), from above and from
///     below (90 degrees around the axis), and from the side (17 degrees around the
///     axis, 57 along it: the longitudinal angle that tells beta_m and the tilt);
///   - `backlit`: the camera in front, the light behind the thread (160 degrees around
///     the axis);
///   - `oblique`: seen from above and along the axis, lit from the front (69 degrees
///     around the axis from the camera);
///   - `back-oblique`: seen from below and along the axis, lit from behind (140 degrees).
/// Backlit (photo_lighting.h's is_backlit(): the light more than 120 degrees around the
/// axis from the camera): `backlit` and `back-oblique`, the others not.
std::vector<Photo> validation_views(int size);

/// A validation capture of \p thread split into the photos to train on and to hold out.
struct ValidationCapture {
    Capture training, heldout;
};

/// \brief validation_views(\p size) of \p thread: `front`, `top`, `bottom` and `side`
/// for training, with `backlit` too if \p train_backlit; held out: `oblique`,
/// `back-oblique` and, unless trained on, `backlit` (so both splits hold out a front-lit
/// and a backlit view that no training photo shares).
ValidationCapture validation_capture(const StraightThread& thread, int size,
                                     bool train_backlit);

/// Renders every photo's image of \p capture with the path tracer (all bounces up to
/// \p max_depth, Mitsuba's meaning), its plies of material \p thread; photo k from
/// stream seed + k (two renders are independent if their seeds differ by at least the
/// number of photos).
void render_photos(Capture& capture, const render::Material& thread, int spp,
                   std::uint64_t seed, int max_depth = 8);

/// \brief The pixels of \p photo, downsampled by \p downsample along each side, that
/// see the thread (row-major, top row first): those where one of \p spp camera rays per
/// (downsampled) pixel hits it and records light (every such ray does under a sky
/// light).
std::vector<bool> thread_pixels(const Capture& capture, const Photo& photo,
                                int downsample = 1, int spp = 8);

/// \brief \p image box-filtered by \p factor along each side (each pixel the mean of
/// factor^2). Throws Error unless \p factor >= 1 divides both sides.
render::Image box_filtered(const render::Image& image, int factor);

/// \brief sqrt(sum |a - b|^2 / sum |b|^2) over the channels of the pixels where \p
/// pixels is true (every pixel if it is empty); 0 if they are all black in \p b. Throws
/// Error if the images' or the mask's sizes differ.
double relative_rms(const render::Image& a, const render::Image& b,
                    const std::vector<bool>& pixels = {});

/// \brief Each photo's relative_rms() between photos.photos[k] and renders.photos[k],
/// both box-filtered by \p downsample, over the (downsampled) pixels of the photo that
/// see the thread. \p renders is the same capture rendered again (render_photos()) with
/// another seed: with the true material its differences are the noise floor (the two
/// renders' noise, about sqrt(2) times one's), with an inverted material a prediction's
/// error. Downsampling averages the per-pixel noise of a few dozen samples per pixel
/// (it falls as 1 / downsample) and keeps what differs smoothly. Throws Error if the
/// captures' photos differ in number or size, or \p downsample does not divide them.
std::vector<double> photo_differences(const Capture& photos, const Capture& renders,
                                      int downsample = 1);

/// \brief The relative RMS difference sqrt(sum |a - b|^2 / sum |b|^2), over the pixels
/// that see the thread, between \p photo
/// rendered with thread parameters \p a and with \p b, under common samples (one path
/// replay, spp per pixel, evaluated twice, with up to k_max_replay_vertices scattering
/// events on the thread): the noise of the renders mostly cancels, so the figure
/// measures how differently the two threads look.
double appearance_difference(const Capture& capture, const Photo& photo,
                             const fiber::ThreadParams<double, 3>& a,
                             const fiber::ThreadParams<double, 3>& b, int spp,
                             std::uint64_t seed);

}  // namespace loom::inverse
