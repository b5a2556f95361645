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

/// Renders every photo's image of \p capture with the path tracer (all bounces up to
/// \p max_depth, Mitsuba's meaning), its plies of material \p thread; photo k from
/// stream seed + k.
void render_photos(Capture& capture, const render::Material& thread, int spp,
                   std::uint64_t seed, int max_depth = 8);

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
