#pragma once

#include <array>
#include <cstdint>
#include <type_traits>
#include <vector>

#include <loom/fiber/bcsdf.h>
#include <loom/inverse/capture.h>

namespace loom::inverse {

/// The most scattering events on the thread a replayed path may have.
inline constexpr int k_max_replay_vertices = 8;

/// \brief One scattering event of a replayed path at a vertex on the thread, in the
/// vertex's fiber frame (x the tangent): a light sample (the path ends at a light) or a
/// bounce (the path goes on to the next vertex). Only eval(h, wo, wi) depends on the
/// thread parameters.
struct ReplayRecord {
    enum class Kind : std::uint8_t { Light, Bounce };
    Kind kind = Kind::Light;
    std::uint8_t vertex = 0;  ///< 0: the camera ray's hit
    std::uint32_t pixel = 0;
    float h = 0;
    Vec3f wo, wi;
    /// Light: incident radiance / (light pdf * samples per pixel), visibility included.
    /// Bounce: 1 / (the proposal density of wi).
    RGB weight;
};

/// \brief How a photo is recorded for replay.
struct ReplaySettings {
    int spp = 8;  ///< camera samples per rendered pixel
    std::uint64_t seed = 0;
    int downsample = 1;  ///< photo pixels per rendered pixel along each side
    /// Scattering events on the thread per path: 1 is direct lighting, more adds the
    /// light the plies scatter onto each other (one bounce direction per vertex).
    int vertices = 6;
};

/// \brief A photo's render with its sampling held fixed (path replay): everything that
/// does not depend on the thread parameters is computed once; replay() then gives the
/// image, and with Dual scalars its exact gradient, for any parameters.
///
/// Light transport: camera rays hit the thread; at every vertex on the thread each light
/// of the photo is sampled once (shadowed by the plies), and a bounce direction is drawn
/// from a fixed proposal (a fiber model, the recording's, mixed half and half with
/// uniform directions so that no direction is starved); bounces that hit the
/// thread again make the next vertex, bounces that leave carry nothing (the lights are
/// all reached by the light samples). Each record's weight divides by the proposal's
/// density, which does not change with the parameters: the replayed image is an
/// unbiased estimate of the photo's radiance for every parameter set, lowest in variance
/// near the recording's. What the camera sees past the thread (the sky, area lights) is
/// the fixed background.
struct ReplayImage {
    int width = 0, height = 0;
    int vertices = 1;
    /// Each camera sample's records in path order: a vertex's bounce comes before the
    /// records of the vertex it leads to.
    std::vector<ReplayRecord> records;
    std::vector<RGB> background;  ///< per pixel
};

namespace detail {
/// record_photo() with the model \p proposal (replay.cpp).
ReplayImage record_photo(const Capture& capture, const Photo& photo,
                         const fiber::Bcsdf& proposal, const ReplaySettings& settings);
}  // namespace detail

/// \brief Records \p photo at its camera's resolution divided by \p settings.downsample;
/// bounce directions are proposed from the fiber model \p proposal: a fiber::Bcsdf, or
/// the parameters of one of its models (a thread's by default, so that `{}` is the
/// default thread).
template <typename Proposal = fiber::ThreadParams<double, 3>>
ReplayImage record_photo(const Capture& capture, const Photo& photo,
                         const Proposal& proposal, const ReplaySettings& settings) {
    if constexpr (std::is_same_v<Proposal, fiber::Bcsdf>)
        return detail::record_photo(capture, photo, proposal, settings);
    else
        return detail::record_photo(capture, photo, fiber::make_bcsdf(proposal),
                                    settings);
}

/// \brief The image of \p replay for the fiber model \p model (ChiangBcsdf, ThreadBcsdf:
/// any model of fiber::Bcsdf on T = float, double or Dual<N>).
template <template <typename, int> class Model, typename T>
std::vector<Spectrum<T, 3>> replay(const ReplayImage& replay, const Model<T, 3>& model) {
    using S = Spectrum<T, 3>;
    std::vector<S> image(replay.background.size());
    for (std::size_t i = 0; i < image.size(); ++i)
        for (int c = 0; c < 3; ++c) image[i][c] = T(replay.background[i][c]);
    // throughput[k]: the path's product of eval / proposal density up to vertex k. A
    // bounce at vertex k is recorded before anything at vertex k + 1 of its path.
    std::array<S, k_max_replay_vertices + 1> throughput;
    throughput[0] = S(T(1));
    for (const ReplayRecord& r : replay.records) {
        const Vec3<T> wo(T(r.wo.x), T(r.wo.y), T(r.wo.z)),
            wi(T(r.wi.x), T(r.wi.y), T(r.wi.z));
        const S f = model.eval(T(r.h), wo, wi);
        S value = throughput[r.vertex] * f;
        for (int c = 0; c < 3; ++c) value[c] *= T(r.weight[c]);
        if (r.kind == ReplayRecord::Kind::Light)
            image[r.pixel] += value;
        else
            throughput[r.vertex + 1] = value;
    }
    return image;
}

}  // namespace loom::inverse
