#pragma once

#include <cstdint>
#include <vector>

#include <loom/fiber/thread.h>
#include <loom/inverse/capture.h>

namespace loom::inverse {

/// \brief One camera sample's first hit on the thread, lit by one light sample: the
/// fiber-frame geometry and the light arriving, visibility included. Its radiance is
/// eval(h, wo, wi) * weight; only eval depends on the thread parameters.
struct ReplayRecord {
    std::uint32_t pixel = 0;
    float h = 0;
    Vec3f wo, wi;  ///< fiber frame (x the tangent)
    RGB weight;    ///< incident radiance / (light pdf * samples per pixel)
};

/// \brief A photo's render with its sampling held fixed (path replay): everything that
/// does not depend on the thread parameters is computed once; replay() then gives the
/// image, and with Dual scalars its exact gradient, for any parameters.
///
/// Light transport: the thread is lit directly (next-event estimation of every light of
/// the photo, one sample each, shadowed by the plies), seen by the camera; what the
/// camera sees past the thread (the sky, area lights) is the fixed background. Light
/// scattered between plies is not modelled (docs/inversion.md).
struct ReplayImage {
    int width = 0, height = 0;
    std::vector<ReplayRecord> records;
    std::vector<RGB> background;  ///< per pixel
};

/// Records \p photo at its camera's resolution divided by \p downsample, \p spp samples
/// per pixel from streams of \p seed.
ReplayImage record_photo(const Capture& capture, const Photo& photo, int spp,
                         std::uint64_t seed, int downsample = 1);

/// The image of \p replay for the thread BCSDF \p model (T = float, double or Dual<N>).
template <typename T>
std::vector<Spectrum<T, 3>> replay(const ReplayImage& replay,
                                   const fiber::ThreadBcsdf<T, 3>& model) {
    std::vector<Spectrum<T, 3>> image(replay.background.size());
    for (std::size_t i = 0; i < image.size(); ++i)
        for (int c = 0; c < 3; ++c) image[i][c] = T(replay.background[i][c]);
    for (const ReplayRecord& r : replay.records) {
        const Vec3<T> wo(T(r.wo.x), T(r.wo.y), T(r.wo.z)),
            wi(T(r.wi.x), T(r.wi.y), T(r.wi.z));
        const Spectrum<T, 3> f = model.eval(T(r.h), wo, wi);
        for (int c = 0; c < 3; ++c) image[r.pixel][c] += f[c] * T(r.weight[c]);
    }
    return image;
}

}  // namespace loom::inverse
