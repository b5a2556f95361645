#pragma once

// The photos as an inversion compares them: each recorded for path replay at a stage's
// resolution, box-filtered to it, with its mask; the relative L2 loss of a render against
// it, and that loss's Gauss-Newton normal equations.

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

#include <loom/fiber/bcsdf.h>
#include <loom/fit/levenberg_marquardt.h>
#include <loom/inverse/capture.h>
#include <loom/inverse/replay.h>
#include <loom/math/autodiff.h>

namespace loom::inverse {

/// \brief A photo box-filtered to the replay's resolution, with its mask (1 where it
/// counts), its replay cut into chunks of whole pixels (a pixel's records are contiguous
/// and start at vertex 0), so that one photo's loss spreads over threads.
struct Target {
    ReplayImage replay;
    std::vector<RGB> pixels;
    std::vector<float> mask;
    double norm = 0;  ///< sum_masked |photo|^2
    /// Chunk k holds the records [chunks[k], chunks[k + 1]); the last entry is the end.
    std::vector<std::size_t> chunks;
    /// sum_masked |background - photo|^2 over the pixels without records: the part of
    /// the loss no parameter changes.
    double untouched = 0;

    std::size_t chunk_count() const { return chunks.size() - 1; }
};

/// \brief \p photo recorded for replay at about \p size pixels along its longer side
/// (the largest factor dividing both sides that leaves at least that many; 0: its
/// resolution) with \p spp samples per rendered pixel, bounces proposed from \p proposal.
/// Throws Error if the camera's film and the image differ in size or the photo is black
/// where its mask counts.
Target make_target(const Capture& capture, const Photo& photo,
                   const fiber::Bcsdf& proposal, int size, int spp, int vertices,
                   std::uint64_t seed);

/// Every photo of \p photos as make_target(), photo i from streams of seed + 977 i.
std::vector<Target> make_targets(const Capture& capture, const std::vector<Photo>& photos,
                                 const fiber::Bcsdf& proposal, int size, int spp,
                                 int vertices, std::uint64_t seed);

/// The scalar type of a fiber model's values (float, double, Dual<N>).
template <typename Model>
using ScalarOf = std::remove_cvref_t<decltype(std::declval<typename Model::Spec>()[0])>;

/// \brief Calls \p pixel_done(pixel, value) for every pixel with records in chunk \p k
/// of \p t, its value the background plus its records' light replayed through \p model.
template <typename Model, typename F>
void replay_chunk(const Target& t, std::size_t k, const Model& model, F&& pixel_done) {
    using S = typename Model::Spec;
    using T = ScalarOf<Model>;
    std::array<S, k_max_replay_vertices + 1> throughput;
    throughput[0] = S(T(1));
    S value(T(0));
    std::uint32_t pixel = 0;
    bool open = false;
    for (std::size_t i = t.chunks[k]; i < t.chunks[k + 1]; ++i) {
        const ReplayRecord& r = t.replay.records[i];
        if (!open || r.pixel != pixel) {
            if (open) pixel_done(pixel, value);
            pixel = r.pixel, open = true;
            for (int c = 0; c < 3; ++c) value[c] = T(t.replay.background[pixel][c]);
        }
        const Vec3<T> wo(T(r.wo.x), T(r.wo.y), T(r.wo.z)),
            wi(T(r.wi.x), T(r.wi.y), T(r.wi.z));
        S v = throughput[r.vertex] * model.eval(T(r.h), wo, wi);
        for (int c = 0; c < 3; ++c) v[c] *= T(r.weight[c]);
        if (r.kind == ReplayRecord::Kind::Light)
            value += v;
        else
            throughput[r.vertex + 1] = v;
    }
    if (open) pixel_done(pixel, value);
}

/// sum_masked |render - photo|^2 over the pixels of chunk \p k of \p t.
template <typename Model>
ScalarOf<Model> chunk_loss(const Target& t, std::size_t k, const Model& model) {
    using T = ScalarOf<Model>;
    T sum(0);
    replay_chunk(t, k, model, [&](std::uint32_t pixel, const typename Model::Spec& v) {
        if (t.mask[pixel] == 0) return;
        for (int c = 0; c < 3; ++c) {
            const T e = v[c] - T(t.pixels[pixel][c]);
            sum += e * e;
        }
    });
    return sum;
}

/// The relative L2 loss sum_masked |render - photo|^2 / sum_masked |photo|^2 of the
/// replayed render of \p params against \p t.
template <typename P>
typename P::Scalar target_loss(const Target& t, const P& params) {
    using T = typename P::Scalar;
    const fiber::model_of_t<P> model(params);
    T sum(t.untouched);
    for (std::size_t k = 0; k < t.chunk_count(); ++k) sum += chunk_loss(t, k, model);
    return sum / T(t.norm);
}

/// \brief The Gauss-Newton normal equations of chunk \p k's part of target_loss() in the
/// N unconstrained variables whose Dual derivatives \p model carries: residuals
/// (render - photo) / sqrt(norm).
template <int N, typename Model>
fit::NormalEquations chunk_normal_equations(const Target& t, std::size_t k,
                                            const Model& model) {
    Eigen::Matrix<double, N, N> jtj = Eigen::Matrix<double, N, N>::Zero();
    Eigen::Vector<double, N> jtr = Eigen::Vector<double, N>::Zero();
    double loss = 0;
    const double scale = 1 / std::sqrt(t.norm);
    replay_chunk(t, k, model, [&](std::uint32_t pixel, const typename Model::Spec& v) {
        if (t.mask[pixel] == 0) return;
        for (int c = 0; c < 3; ++c) {
            const double r = (v[c].value() - double(t.pixels[pixel][c])) * scale;
            const Eigen::Vector<double, N> j = v[c].derivatives() * scale;
            loss += r * r;
            jtr += r * j;
            jtj.noalias() += j * j.transpose();
        }
    });
    return {loss, std::vector<double>(jtj.data(), jtj.data() + N * N),
            std::vector<double>(jtr.data(), jtr.data() + N)};
}

/// The sum of \p parts (normal equations of the same variables).
fit::NormalEquations sum_normal_equations(const std::vector<fit::NormalEquations>& parts);

}  // namespace loom::inverse
