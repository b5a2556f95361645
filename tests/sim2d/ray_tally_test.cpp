// The tally's weights: exp(-sigma_a L) in fixed point, summed per row, by both kernels
// (AVX2 where the CPU has it, and SSE2), against exp in double.

#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include <loom/core/rng.h>
#include <loom/sim2d/lane_tracer.h>
#include <loom/sim2d/ray_tally.h>

namespace loom::sim2d {
namespace {

using Kernel = void (*)(const float*, std::size_t, const std::int32_t*, const float*,
                        std::size_t, std::uint64_t*);

std::vector<std::pair<const char*, Kernel>> kernels() {
    std::vector<std::pair<const char*, Kernel>> k{
        {"generic", lanes::add_weights_generic}};
    if (LaneTracer::uses_avx2()) k.emplace_back("avx2", lanes::add_weights_avx2);
    return k;
}

}  // namespace

TEST(RayTally, WeightsAreExpOfMinusSigmaLengthInFixedPoint) {
    // Nine sigma_a: two groups of 8 lanes, the second padded.
    const std::vector<float> sigma{0, 0.02f, 0.05f, 0.1f, 0.5f, 1, 3, 17, 1e6f};
    std::vector<float> padded(16, 0);
    std::copy(sigma.begin(), sigma.end(), padded.begin());
    Rng rng(3, 0);
    const std::size_t n = 4000, rows = 5;
    std::vector<std::int32_t> row(n);
    std::vector<float> length(n);
    for (std::size_t j = 0; j < n; ++j) {
        row[j] = std::int32_t(rng.uniform_below(rows + 1)) - 1;  // -1: not tallied
        length[j] = j < 10 ? float(j) * 1e-7f : 40 * rng.uniform_float();
    }
    for (const auto& [name, kernel] : kernels()) {
        std::vector<std::uint64_t> sums(rows * 16, 0);
        kernel(padded.data(), 2, row.data(), length.data(), n, sums.data());
        for (std::size_t r = 0; r < rows; ++r)
            for (std::size_t s = 0; s < sigma.size(); ++s) {
                // Each weight within 4 float ulps of exp (and its fixed point's
                // rounding).
                double exact = 0, slack = 0;
                for (std::size_t j = 0; j < n; ++j)
                    if (row[j] == std::int32_t(r)) {
                        const double w = std::exp(-double(sigma[s] * length[j]));
                        exact += w * WeightSums::fixed_scale;
                        slack += 4 * 0x1p-24 * w * WeightSums::fixed_scale + 0.5;
                    }
                const double got = double(sums[r * 16 + s]);
                EXPECT_LE(std::abs(got - exact), slack)
                    << name << ": row " << r << ", sigma_a " << sigma[s];
                if (s == 0) {
                    EXPECT_EQ(got, std::round(exact));  // weights of exactly 1
                }
            }
        for (std::size_t r = 0; r < rows; ++r)
            for (std::size_t s = sigma.size(); s < 16; ++s)  // padding: sigma_a = 0
                EXPECT_EQ(sums[r * 16 + s], sums[r * 16]) << name;
    }
}

TEST(RayTally, WeightSumsAddEveryRayToItsRowOnly) {
    const std::vector<double> sigma{0, 0.1};
    WeightSums sums(sigma, 3);
    ASSERT_EQ(sums.rows(), 3u);
    const std::vector<std::int32_t> rows{2, -1, 0, 2};
    const std::vector<float> lengths{1, 5, 0, 2};
    sums.add(rows, lengths);
    const auto fixed = [](double w) { return WeightSums::to_fixed(float(w)); };
    EXPECT_EQ(sums.at(0, 0), fixed(1));
    EXPECT_EQ(sums.at(0, 1), fixed(1));
    EXPECT_EQ(sums.at(1, 0), 0u);
    EXPECT_EQ(sums.at(1, 1), 0u);
    EXPECT_EQ(sums.at(2, 0), 2 * fixed(1));
    EXPECT_NEAR(double(sums.at(2, 1)),
                double(fixed(std::exp(-0.1)) + fixed(std::exp(-0.2))), 8);
}

TEST(RayTally, WeightsBeyondTheFixedPointsResolutionAreZero) {
    // e^-30 * 2^28 < 1e-4: rounds to 0, as does every longer path's weight.
    WeightSums sums(std::vector<double>{1}, 1);
    const std::vector<std::int32_t> rows{0, 0, 0};
    const std::vector<float> lengths{30, 200, 1e30f};
    sums.add(rows, lengths);
    EXPECT_EQ(sums.at(0, 0), 0u);
    sums.add(std::vector<std::int32_t>{0}, std::vector<float>{20});
    EXPECT_EQ(sums.at(0, 0), WeightSums::to_fixed(float(std::exp(-20.0))));
}

}  // namespace loom::sim2d
