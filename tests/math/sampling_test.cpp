#include <array>

#include <gtest/gtest.h>

#include <loom/math/sampling.h>

#include "support/statistics.h"

namespace loom {

using V = Vec3<double>;
using P2 = Point2<double>;

namespace {
constexpr int k_samples = 200000;
const double k_level = test::sidak_level(0.01, 5);

P2 uniform2(Rng& rng) {
    return {rng.uniform_double(), rng.uniform_double()};
}

void expect_fits(const test::Chi2Result& r) {
    EXPECT_GT(r.p_value, k_level) << r.summary;
}
}  // namespace

TEST(Warps, UniformSphereMatchesPdf) {
    expect_fits(test::chi2_test_sphere(
        [](Rng& rng) { return std::optional<V>(sample_uniform_sphere(uniform2(rng))); },
        [](const V&) { return uniform_sphere_pdf<double>(); }, k_samples, 20, 40, 1));
}

TEST(Warps, UniformHemisphereMatchesPdf) {
    expect_fits(test::chi2_test_sphere(
        [](Rng& rng) {
            return std::optional<V>(sample_uniform_hemisphere(uniform2(rng)));
        },
        [](const V& w) { return w.z >= 0 ? uniform_hemisphere_pdf<double>() : 0.0; },
        k_samples, 20, 40, 2, 4, 2));
}

TEST(Warps, CosineHemisphereMatchesPdf) {
    expect_fits(test::chi2_test_sphere(
        [](Rng& rng) {
            return std::optional<V>(sample_cosine_hemisphere(uniform2(rng)));
        },
        [](const V& w) { return cosine_hemisphere_pdf(w.z); }, k_samples, 20, 40, 3, 4,
        2));
}

TEST(Warps, UniformConeMatchesPdf) {
    const double cos_max = 0.7;
    expect_fits(test::chi2_test_sphere(
        [&](Rng& rng) {
            return std::optional<V>(sample_uniform_cone(uniform2(rng), cos_max));
        },
        [&](const V& w) { return w.z >= cos_max ? uniform_cone_pdf(cos_max) : 0.0; },
        k_samples, 40, 40, 4, 4, 2));
}

TEST(Warps, ConcentricDiskIsUniformOnTheDisk) {
    // Lift the disc to the hemisphere with z = sqrt(1 - r^2) (Malley): uniform area on
    // the disc is then the cosine density, which the sphere harness can test.
    expect_fits(test::chi2_test_sphere(
        [](Rng& rng) {
            P2 d = sample_uniform_disk_concentric(uniform2(rng));
            EXPECT_LE(d.x * d.x + d.y * d.y, 1 + 1e-12);
            return std::optional<V>(
                V(d.x, d.y, std::sqrt(std::max(0.0, 1 - d.x * d.x - d.y * d.y))));
        },
        [](const V& w) { return w.z >= 0 ? w.z * uniform_disk_pdf<double>() : 0.0; },
        k_samples, 20, 40, 5, 4, 2));
}

TEST(SampleDiscrete, FrequenciesMatchWeightsAndRemappedIsUniform) {
    std::array<double, 4> w = {0.5, 0.0, 1.5, 2.0};
    std::array<int, 4> counts{};
    std::array<double, 4> remapped_sum{};
    Rng rng(6, 0);
    const int n = 100000;
    for (int i = 0; i < n; ++i) {
        double pmf = 0, u2 = 0;
        int k =
            sample_discrete(std::span<const double>(w), rng.uniform_double(), &pmf, &u2);
        ASSERT_GE(k, 0);
        ASSERT_DOUBLE_EQ(pmf, w[k] / 4.0);
        ASSERT_GE(u2, 0.0);
        ASSERT_LT(u2, 1.0);
        ++counts[k];
        remapped_sum[k] += u2;
    }
    EXPECT_EQ(counts[1], 0);
    for (int k : {0, 2, 3}) {
        double p = w[k] / 4;
        EXPECT_NEAR(counts[k], n * p, 5 * std::sqrt(n * p * (1 - p)));
        EXPECT_NEAR(remapped_sum[k] / counts[k], 0.5, 5 * 0.29 / std::sqrt(counts[k]));
    }
}

TEST(SampleDiscrete, EdgesAndAllZero) {
    std::array<double, 3> w = {1.0, 0.0, 0.0};
    EXPECT_EQ(sample_discrete(std::span<const double>(w), 0.999999999), 0);
    std::array<double, 3> z = {0.0, 0.0, 0.0};
    double pmf = 1;
    EXPECT_EQ(sample_discrete(std::span<const double>(z), 0.5, &pmf), -1);
    EXPECT_EQ(pmf, 0.0);
}

}  // namespace loom
