#include <cmath>

#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/yarn/relax.h>

namespace loom::yarn {
namespace {

Patch patch_of(const std::string& pattern, int ends = 0, int picks = 0, int nodes = 8,
               double flatness = 1) {
    PatchLayout layout;
    layout.ends = ends;
    layout.picks = picks;
    layout.nodes_per_crossing = nodes;
    layout.flatness = flatness;
    return initial_patch(builtin_draft(pattern), layout);
}

TEST(Relax, InitialPlainPatchFollowsTheDrawdown) {
    Patch p = patch_of("plain", 2, 2);
    ASSERT_EQ(p.yarns.size(), 4u);
    EXPECT_DOUBLE_EQ(p.lattice_a.x(), 2);
    EXPECT_DOUBLE_EQ(p.lattice_b.y(), 2);
    // Warp end 0 is over pick 0 (plain: over where i + j is even): at their crossing it
    // lies above the mid-plane and the pick below it.
    EXPECT_GT(p.yarns[0].points[0].z(), 0);
    EXPECT_LT(p.yarns[2].points[0].z(), 0);
    EXPECT_LT(p.yarns[0].points[8].z(), 0);  // under pick 1
}

class RelaxGradient : public testing::TestWithParam<double> {};

// Round yarns (flatness 1) and flattened ones, whose contact metric stretches z.
TEST_P(RelaxGradient, EnergyGradientMatchesFiniteDifferences) {
    Patch p = patch_of("twill:2/1", 3, 3, 4, GetParam());
    // Perturb so every term is active, and push two yarns into contact.
    for (PatchYarn& y : p.yarns)
        for (std::size_t k = 0; k < y.points.size(); ++k)
            y.points[k] +=
                Eigen::Vector3d(0.01 * std::sin(3.0 * k), 0.02 * std::cos(5.0 * k),
                                0.05 * std::sin(1.0 + k));
    RelaxParams params;
    std::vector<std::vector<double>> rest = segment_lengths(p);
    for (double& l : rest[0]) l *= 1.05;
    std::vector<double> grad;
    patch_energy(p, rest, params, &grad);
    std::size_t index = 0;
    for (std::size_t y = 0; y < p.yarns.size(); ++y)
        for (std::size_t k = 0; k < p.yarns[y].points.size(); ++k, index += 3)
            for (int c = 0; c < 3; ++c) {
                if ((index / 3 + std::size_t(c)) % 5 != 0)
                    continue;  // a sample of entries
                Patch plus = p, minus = p;
                const double h = 1e-6;
                plus.yarns[y].points[k][c] += h;
                minus.yarns[y].points[k][c] -= h;
                double fd = (patch_energy(plus, rest, params, nullptr)
                             - patch_energy(minus, rest, params, nullptr))
                            / (2 * h);
                EXPECT_NEAR(grad[index + std::size_t(c)], fd, 1e-5 * (1 + std::abs(fd)))
                    << "yarn " << y << " node " << k << " coord " << c;
            }
}

// The supplement's patch: a 6 x 6 plain weave relaxes to equilibrium with the energy
// never increasing, no yarn cutting into another, and seams that match.
TEST(Relax, PlainWeaveRelaxesToASeamlessEquilibrium) {
    Patch p = patch_of("plain", 6, 6);
    RelaxParams params;
    RelaxReport r = relax(p, params);
    EXPECT_TRUE(r.converged) << "residual " << r.residual << " after " << r.iterations;
    EXPECT_LT(r.energy, r.initial_energy);
    for (std::size_t i = 1; i < r.energies.size(); ++i)
        EXPECT_LE(r.energies[i], r.energies[i - 1]);
    EXPECT_GE(min_clearance(p), 1 - 1e-2);
    // Warp yarns still cross over and under in turn: the weave did not come apart.
    EXPECT_GT(p.yarns[0].points[0].z(), p.yarns[6].points[0].z());
    EXPECT_LT(p.yarns[0].points[8].z(), p.yarns[7].points[0].z());
}

INSTANTIATE_TEST_SUITE_P(Flatness, RelaxGradient, testing::Values(1.0, 0.45));

// Flattened yarns: the relaxed plain weave keeps crossing yarns their half-heights apart
// vertically and neighbours their half-widths apart in the plane, and is thinner than
// the round one.
TEST(Relax, FlattenedYarnsKeepTheirEllipticalCrossSections) {
    auto thickness = [](const Patch& p) {
        double top = -1e9, bottom = 1e9;
        for (const PatchYarn& y : p.yarns)
            for (const Eigen::Vector3d& q : y.points) {
                top = std::max(top, q.z() + y.half_height);
                bottom = std::min(bottom, q.z() - y.half_height);
            }
        return top - bottom;
    };
    Patch round = patch_of("plain", 4, 4), flat = patch_of("plain", 4, 4, 8, 0.5);
    EXPECT_DOUBLE_EQ(flat.yarns[0].half_width, 0.25);
    EXPECT_DOUBLE_EQ(flat.yarns[0].half_height, 0.125);
    RelaxParams params;
    ASSERT_TRUE(relax(round, params).converged);
    RelaxReport r = relax(flat, params);
    ASSERT_TRUE(r.converged) << "residual " << r.residual;
    EXPECT_GE(min_clearance(flat), 1 - 1e-2);
    EXPECT_LT(thickness(flat), 0.75 * thickness(round));
    // Warp end 0 and pick 0 cross at node 0 of both: their vertical gap is at least the
    // sum of the half-heights, and no more than 10 % beyond it (they touch).
    const double gap = flat.yarns[0].points[0].z() - flat.yarns[4].points[0].z();
    EXPECT_GE(gap, (1 - 1e-2) * 0.25);
    EXPECT_LE(gap, 1.1 * 0.25);
}

TEST(Relax, RejectsBadParameters) {
    Patch p = patch_of("plain");
    RelaxParams params;
    params.contraction = 0.1;
    EXPECT_THROW(relax(p, params), Error);
    params = RelaxParams{};
    params.stretch = std::nan("");
    EXPECT_THROW(relax(p, params), Error);
    EXPECT_THROW(patch_of("plain", 2, 2, 8, 0.05), Error);
    EXPECT_THROW(patch_of("plain", 2, 2, 8, std::nan("")), Error);
}

}  // namespace
}  // namespace loom::yarn

namespace loom::yarn {
namespace {

TEST(Relax, PatchSizesMustHoldWholeRepeats) {
    PatchLayout layout;
    layout.ends = 6;
    layout.picks = 8;
    EXPECT_NO_THROW(initial_patch(builtin_draft("twill:2/1"), PatchLayout{6, 6, 8, 1.0}));
    EXPECT_THROW(initial_patch(builtin_draft("twill:2/2"), layout), Error);  // 6 % 4
    EXPECT_THROW(initial_patch(builtin_draft("satin:5"), PatchLayout{6, 6, 8, 1.0}),
                 Error);
}

}  // namespace
}  // namespace loom::yarn
