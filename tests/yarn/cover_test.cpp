// yarn::cover_factor, and weaving at a density (at_density, at_scale).

#include <cmath>

#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/yarn/cover.h>
#include <loom/yarn/weave.h>

namespace loom::yarn {
namespace {

// Straight yarns seen from above: Peirce's fabric cover c1 + c2 - c1 c2, c = d / p. The
// initial patch's yarns run straight in plan view, so the grid (80 points per mm, the
// yarn edges between its points) gives it exactly.
TEST(CoverFactor, StraightYarnsGivePeircesCover) {
    WeaveDraft d = builtin_draft("twill:2/1");
    const Patch plain = initial_patch(builtin_draft("plain"), {});
    EXPECT_NEAR(cover_factor(plain, 80), 0.5 + 0.5 - 0.25, 1e-12);
    d.warp_thickness.assign(d.warp_thickness.size(), 0.8);
    d.weft_thickness.assign(d.weft_thickness.size(), 0.3);
    const Patch twill = initial_patch(d, {.ends = 6, .picks = 6});
    EXPECT_NEAR(cover_factor(twill, 80), 0.8 + 0.3 - 0.8 * 0.3, 1e-12);
    // A coarser grid only rounds the yarn edges to its points.
    EXPECT_NEAR(cover_factor(twill, 7), 0.86, 1.0 / 7);
    EXPECT_THROW(cover_factor(twill, 0.5), Error);
    EXPECT_THROW(cover_factor(twill, NAN), Error);
}

// Relaxing bends the yarns over and under but hardly moves them across: the cover stays
// near Peirce's, and a yarn shifted sideways by half its spacing still covers as much.
TEST(CoverFactor, FollowsTheYarnsWhereTheyLie) {
    WeaveOptions options;
    const Weave w = weave(builtin_draft("plain"), options);
    ASSERT_TRUE(w.relax.converged);
    EXPECT_NEAR(cover_factor(w.patch, 64), 0.75, 0.02);
    Patch shifted = initial_patch(builtin_draft("plain"), {.ends = 4, .picks = 4});
    for (Eigen::Vector3d& p : shifted.yarns[1].points) p.x() += 0.5;
    // Warp 1 now lies against warp 2 (gap closed) and leaves a gap beside warp 0: the
    // same cover.
    EXPECT_NEAR(cover_factor(shifted, 80), 0.75, 1e-12);
    for (Eigen::Vector3d& p : shifted.yarns[1].points) p.x() += 0.25;
    // Now it overlaps warp 2 by a quarter of a spacing: a quarter of its column is lost.
    EXPECT_NEAR(cover_factor(shifted, 80), 0.75 - 0.25 / 4 * 0.5, 1e-12);
}

TEST(Density, ScalesSpacingAndThicknessAlike) {
    const WeaveDraft d = builtin_draft("satin:5");
    EXPECT_DOUBLE_EQ(density(d).ends, 10);
    const WeaveDraft fine = at_density(d, {40, 25});
    EXPECT_DOUBLE_EQ(density(fine).ends, 40);
    EXPECT_DOUBLE_EQ(density(fine).picks, 25);
    EXPECT_DOUBLE_EQ(fine.warp_spacing[0], 0.25);
    EXPECT_DOUBLE_EQ(fine.warp_thickness[0], 0.125);
    EXPECT_DOUBLE_EQ(fine.weft_thickness[0], 0.2);
    EXPECT_THROW(at_density(d, {0, 25}), Error);
    EXPECT_THROW(at_density(d, {40, NAN}), Error);
    EXPECT_THROW(at_density(d, {2000, 25}), Error);
}

// Threads nearly as thick as their spacing close the cloth: Peirce's cover 0.99 at 0.9.
TEST(Density, ThickerThreadsCloseTheCloth) {
    const WeaveDraft thick =
        with_thickness(at_density(builtin_draft("plain"), {30, 20}), 0.9);
    EXPECT_DOUBLE_EQ(thick.warp_thickness[0], 0.9 * 10.0 / 30);
    EXPECT_DOUBLE_EQ(thick.weft_thickness[1], 0.9 * 10.0 / 20);
    const Patch p = initial_patch(thick, {.ends = 2, .picks = 2, .flatness = 0.2});
    EXPECT_NEAR(cover_factor(p, 300), 0.9 + 0.9 - 0.81, 1e-3);  // edges on the grid
    EXPECT_THROW(with_thickness(thick, 0.01), Error);
    EXPECT_THROW(with_thickness(thick, 2), Error);
    EXPECT_THROW(with_thickness(thick, NAN), Error);
}

// A cloth woven twice as dense in both directions, with the threads' stiffnesses scaled
// as at_scale says, is the draft's cloth at half the size: every node, in the same
// number of steps.
TEST(Density, AClothWovenDenserIsTheSameClothSmaller) {
    WeaveOptions options;
    options.layout.flatness = 0.6;
    const Weave native = weave(builtin_draft("twill:2/1"), options);
    options.density = {20, 20};
    const Weave dense = weave(builtin_draft("twill:2/1"), options);
    ASSERT_TRUE(native.relax.converged && dense.relax.converged);
    EXPECT_EQ(native.relax.iterations, dense.relax.iterations);
    EXPECT_NEAR(dense.relax.energy, 0.5 * native.relax.energy,
                1e-9 * native.relax.energy);
    double worst = 0;
    for (std::size_t y = 0; y < native.patch.yarns.size(); ++y) {
        const auto& a = native.patch.yarns[y].points;
        const auto& b = dense.patch.yarns[y].points;
        ASSERT_EQ(a.size(), b.size());
        for (std::size_t k = 0; k < a.size(); ++k)
            worst = std::max(worst, (0.5 * a[k] - b[k]).norm());
    }
    EXPECT_LT(worst, 1e-9);
    EXPECT_DOUBLE_EQ(dense.patch.lattice_a.x(), 0.5 * native.patch.lattice_a.x());
    EXPECT_NEAR(cover_factor(dense.patch, 128), cover_factor(native.patch, 64), 1e-12);
}

}  // namespace
}  // namespace loom::yarn
