#pragma once

// The photos as an inversion compares them: each recorded for path replay at a stage's
// resolution, box-filtered to it, with its mask; the relative L2 loss of a render against
// it, and that loss's Gauss-Newton normal equations.

#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <vector>

#include <loom/fiber/bcsdf.h>
#include <loom/fit/levenberg_marquardt.h>
#include <loom/inverse/capture.h>
#include <loom/inverse/replay.h>
#include <loom/math/autodiff.h>

namespace loom::inverse {

/// A photo box-filtered to the replay's resolution, with its mask (1 where it counts).
struct Target {
    ReplayImage replay;
    std::vector<RGB> pixels;
    std::vector<float> mask;
    double norm = 0;    ///< sum_masked |photo|^2
    int residuals = 0;  ///< masked pixels times channels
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

/// The relative L2 loss sum_masked |render - photo|^2 / sum_masked |photo|^2 of the
/// replayed render of \p params against \p t.
template <typename P>
typename P::Scalar target_loss(const Target& t, const P& params) {
    using T = typename P::Scalar;
    const std::vector<Spectrum<T, 3>> img =
        replay(t.replay, fiber::model_of_t<P>(params));
    T sum(0);
    for (std::size_t i = 0; i < img.size(); ++i) {
        if (t.mask[i] == 0) continue;
        for (int c = 0; c < 3; ++c) {
            const T e = img[i][c] - T(t.pixels[i][c]);
            sum += e * e;
        }
    }
    return sum / T(t.norm);
}

/// \brief The Gauss-Newton normal equations of target_loss() in the N unconstrained
/// variables whose Dual derivatives \p params carries: residuals (render - photo) /
/// sqrt(norm).
template <int N, typename P>
fit::NormalEquations target_normal_equations(const Target& t, const P& params) {
    const std::vector<Spectrum<Dual<N>, 3>> img =
        replay(t.replay, fiber::model_of_t<P>(params));
    Eigen::Matrix<double, N, N> jtj = Eigen::Matrix<double, N, N>::Zero();
    Eigen::Vector<double, N> jtr = Eigen::Vector<double, N>::Zero();
    double loss = 0;
    const double scale = 1 / std::sqrt(t.norm);
    for (std::size_t i = 0; i < img.size(); ++i) {
        if (t.mask[i] == 0) continue;
        for (int c = 0; c < 3; ++c) {
            const double r = (img[i][c].value() - double(t.pixels[i][c])) * scale;
            Eigen::Vector<double, N> j;
            for (int k = 0; k < N; ++k) j[k] = img[i][c].derivatives()[k] * scale;
            loss += r * r;
            jtr += r * j;
            jtj.noalias() += j * j.transpose();
        }
    }
    return {loss, std::vector<double>(jtj.data(), jtj.data() + N * N),
            std::vector<double>(jtr.data(), jtr.data() + N)};
}

/// The sum of \p parts (normal equations of the same variables).
fit::NormalEquations sum_normal_equations(const std::vector<fit::NormalEquations>& parts);

}  // namespace loom::inverse
