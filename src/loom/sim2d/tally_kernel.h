#pragma once

// The tally's 8-lane kernels: the azimuth bins of a chunk of exit directions
// (angle_bins.h) and the weights exp(-sigma_a L) of a chunk of rays summed in fixed point
// (ray_tally.h). Included, like the lane tracer's kernels, by lane_kernel_avx2.cpp and
// lane_kernel_generic.cpp, with LOOM_BINS_KERNEL and LOOM_WEIGHTS_KERNEL naming the
// functions.

#include <numbers>

#include <loom/sim2d/angle_bins.h>
#include <loom/sim2d/ray_tally.h>

#include "lane_simd.h"

namespace loom::sim2d::lanes {
namespace {

using F4 = float __attribute__((vector_size(16)));
using I4 = std::int32_t __attribute__((vector_size(16)));
using D = double __attribute__((vector_size(32)));
using Q = std::uint64_t __attribute__((vector_size(32)));

V vabs(V x) {
    return V(U(x) & 0x7fffffffu);
}

V vmin(V a, V b) {
    return a < b ? a : b;
}

/// |x| with the sign bit of s (so -0 counts as negative, as for std::copysign).
V copy_sign(V x, V s) {
    return V((U(x) & 0x7fffffffu) | (U(s) & 0x80000000u));
}

/// \brief e^x for x <= 0, to about 2 float ulps, and exactly 1 at 0: x = k ln 2 + r with
/// |r| <= ln 2 / 2 (Cody and Waite's two-part ln 2, so that k ln 2 is exact), e^r by its
/// Taylor polynomial to r^7 (truncation error below 1e-8 of e^r), times 2^k built from
/// its exponent bits. Below -30 it is e^-30, which rounds to 0 in the tallies' fixed
/// point as every smaller weight does (and keeps 2^k a normal float).
V exp_nonpositive(V x) {
    x = vmax(x, splat(-30.0f));
    const V shift = splat(0x1.8p23f);  // adding it rounds to an integer
    const V k = (x * std::numbers::log2e_v<float> + shift) - shift;
    const V r = (x - k * 0.693359375f) - k * -2.12194440e-4f;
    V p = splat(1.0f / 5040);
    for (const float c : {1.0f / 720, 1.0f / 120, 1.0f / 24, 1.0f / 6, 0.5f, 1.0f, 1.0f})
        p = p * r + c;
    const I two_k = (__builtin_convertvector(k, I) + 127) << 23;
    return p * V(two_k);
}

/// Adds the weights \p w in [0, 1] in fixed point (WeightSums::to_fixed) to row[0..8).
/// w * 2^28 is exact in double and below 2^31: the int32 conversion truncates exactly as
/// the int64 one does.
void add_fixed(V w, std::uint64_t* row) {
#if defined(__AVX2__)
    const __m256 all = __m256(w);
    const __m256d scale = _mm256_set1_pd(WeightSums::fixed_scale),
                  half = _mm256_set1_pd(0.5);
    const auto add_half = [&](__m128 ws, std::uint64_t* to) {
        const __m256d d = _mm256_add_pd(_mm256_mul_pd(_mm256_cvtps_pd(ws), scale), half);
        const __m256i q = _mm256_cvtepi32_epi64(_mm256_cvttpd_epi32(d));
        const __m256i sum = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(to));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(to), _mm256_add_epi64(sum, q));
    };
    add_half(_mm256_castps256_ps128(all), row);
    add_half(_mm256_extractf128_ps(all, 1), row + 4);
#else
    const auto add_half = [](F4 half, std::uint64_t* to) {
        const D d = __builtin_convertvector(half, D) * WeightSums::fixed_scale + 0.5;
        const Q q = __builtin_convertvector(__builtin_convertvector(d, I4), Q);
        Q sum;
        __builtin_memcpy(&sum, to, sizeof sum);
        sum += q;
        __builtin_memcpy(to, &sum, sizeof sum);
    };
    add_half(__builtin_shufflevector(w, w, 0, 1, 2, 3), row);
    add_half(__builtin_shufflevector(w, w, 4, 5, 6, 7), row + 4);
#endif
}

/// The azimuth bins of 8 directions (azimuth_bins), or -1 in lanes that must ask
/// exact_azimuth_bin: no direction, or within the margin of a bin edge.
I fast_azimuth_bins(V x, V y, float scale, float margin, int bins) {
    constexpr float pi = std::numbers::pi_v<float>;
    const V ax = vabs(x), ay = vabs(y);
    const V hi = vmax(ax, ay);
    const I valid = hi > 0;  // false for no direction or NaN
    const V t = valid ? vmin(ax, ay) / hi : splat(0), t2 = t * t;
    const V a = t
                * (0.9998660f
                   + t2
                         * (-0.3302995f
                            + t2 * (0.1801410f + t2 * (-0.0851330f + t2 * 0.0208351f))));
    // The angle in the first quadrant, then in the upper half, then signed as y.
    const V first = pi / 4 + copy_sign(pi / 4 - a, ay - ax);
    const V upper = pi / 2 - copy_sign(pi / 2 - first, x);
    const V u = (copy_sign(upper, y) + pi) * scale;
    const I nearest_edge = __builtin_convertvector(u + 0.5f, I);
    const I near = vabs(u - __builtin_convertvector(nearest_edge, V)) <= margin;
    const I bin = __builtin_convertvector(u, I);
    const I last = splat_i(bins - 1);
    return (valid & ~near) ? (bin < last ? bin : last) : splat_i(-1);
}

}  // namespace

void LOOM_BINS_KERNEL(const float* dx, const float* dy, std::size_t n, int bins,
                      std::int32_t* out) {
    const float scale = float(bins / (2 * std::numbers::pi));
    const float margin = float(azimuth_bin_margin / (2 * std::numbers::pi) * bins);
    const auto store = [&](I b, std::size_t j, std::size_t count) {
        for (std::size_t l = 0; l < count; ++l)
            out[j + l] = b[l] >= 0 ? b[l] : exact_azimuth_bin(dx[j + l], dy[j + l], bins);
    };
    std::size_t j = 0;
    for (; j + W <= n; j += W)
        store(fast_azimuth_bins(load(dx + j), load(dy + j), scale, margin, bins), j, W);
    if (j < n) {
        V x = splat(1), y = splat(0);
        for (std::size_t l = 0; j + l < n; ++l) x[l] = dx[j + l], y[l] = dy[j + l];
        store(fast_azimuth_bins(x, y, scale, margin, bins), j, n - j);
    }
}

void LOOM_WEIGHTS_KERNEL(const float* sigma, std::size_t groups, const std::int32_t* rows,
                         const float* lengths, std::size_t n, std::uint64_t* sums) {
    const std::size_t stride = groups * W;
    for (std::size_t j = 0; j < n; ++j) {
        if (rows[j] < 0) continue;
        std::uint64_t* row = sums + std::size_t(rows[j]) * stride;
        const V length = splat(lengths[j]);
        for (std::size_t g = 0; g < groups; ++g)
            add_fixed(exp_nonpositive(-load(sigma + g * W) * length), row + g * W);
    }
}

}  // namespace loom::sim2d::lanes
