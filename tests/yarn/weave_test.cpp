// yarn::weave: the step sequence it stands for (minimal repeat, initial patch, relax,
// plies), its crop of a draft of several repeats, the periodic patch it makes, and its
// stop.

#include <atomic>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/yarn/weave.h>

namespace loom::yarn {
namespace {

/// \p d (one repeat) repeated \p n times across and up.
WeaveDraft tiled_draft(const WeaveDraft& d, int n) {
    WeaveDraft t = d;
    t.ends = n * d.ends;
    t.picks = n * d.picks;
    t.warp_over.assign(std::size_t(t.ends) * std::size_t(t.picks), 0);
    for (int j = 0; j < t.picks; ++j)
        for (int i = 0; i < t.ends; ++i)
            t.warp_over[std::size_t(j) * std::size_t(t.ends) + std::size_t(i)] =
                d.over(i % d.ends, j % d.picks);
    const auto repeat = [n](auto v) {
        auto out = v;
        for (int k = 1; k < n; ++k) out.insert(out.end(), v.begin(), v.end());
        return out;
    };
    t.warp_colors = repeat(d.warp_colors);
    t.weft_colors = repeat(d.weft_colors);
    t.warp_spacing = repeat(d.warp_spacing);
    t.warp_thickness = repeat(d.warp_thickness);
    t.weft_spacing = repeat(d.weft_spacing);
    t.weft_thickness = repeat(d.weft_thickness);
    return t;
}

void expect_same_patch(const Patch& a, const Patch& b) {
    EXPECT_EQ(a.lattice_a, b.lattice_a);
    EXPECT_EQ(a.lattice_b, b.lattice_b);
    ASSERT_EQ(a.yarns.size(), b.yarns.size());
    for (std::size_t y = 0; y < a.yarns.size(); ++y)
        EXPECT_EQ(a.yarns[y].points, b.yarns[y].points);
}

void expect_same_plies(const std::vector<PliedYarn>& a, const std::vector<PliedYarn>& b) {
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t y = 0; y < a.size(); ++y) {
        EXPECT_EQ(a[y].ply_radius, b[y].ply_radius);
        ASSERT_EQ(a[y].plies.size(), b[y].plies.size());
        for (std::size_t k = 0; k < a[y].plies.size(); ++k)
            for (std::size_t c = 0; c < a[y].plies[k].control.size(); ++c) {
                const Vec3d &p = a[y].plies[k].control[c], &q = b[y].plies[k].control[c];
                EXPECT_TRUE(p.x == q.x && p.y == q.y && p.z == q.z);
            }
    }
}

// weave() is the sequence `loom weave` and `loom predict` ran step by step.
TEST(Weave, IsTheStepsInOrder) {
    const WeaveDraft full = builtin_draft("twill:2/1");
    WeaveOptions options;
    options.layout.flatness = 0.6;
    options.relax.max_iterations = 300;
    const Weave w = weave(full, options);
    ASSERT_TRUE(w.complete);

    const Repeat repeat = minimal_repeat(full);
    Patch patch = initial_patch(crop(full, repeat), options.layout);
    const RelaxReport report = relax(patch, options.relax);
    EXPECT_EQ(w.repeat.ends, repeat.ends);
    EXPECT_EQ(w.repeat.picks, repeat.picks);
    EXPECT_EQ(w.relax.energy, report.energy);
    EXPECT_EQ(w.relax.iterations, report.iterations);
    expect_same_patch(w.patch, patch);
    expect_same_plies(w.plies, ply_patch(patch, options.plies));
}

// A draft of 3 x 3 repeats weaves the patch of one repeat (the minimal tile), and that
// patch tiles the plane: every yarn's last node continues into its first node moved by
// the yarn's period, a lattice vector, one node spacing along the yarn away.
TEST(Weave, CropsToTheMinimalRepeatAndTiles) {
    const WeaveDraft one = builtin_draft("plain");
    WeaveOptions options;
    options.relax_patch = false;
    const Weave big = weave(tiled_draft(one, 3), options), small = weave(one, options);
    EXPECT_EQ(big.draft.ends, one.ends);
    EXPECT_EQ(big.draft.picks, one.picks);
    EXPECT_TRUE(big.repeat.whole);
    expect_same_patch(big.patch, small.patch);
    for (const PatchYarn& y : big.patch.yarns) {
        EXPECT_TRUE(y.period == big.patch.lattice_a || y.period == big.patch.lattice_b);
        const Eigen::Vector3d step = y.points.front() + y.period - y.points.back();
        const Eigen::Vector3d first = y.points[1] - y.points[0];
        EXPECT_NEAR(step.head<2>().norm(), first.head<2>().norm(), 1e-12);
    }
    EXPECT_EQ(big.plies.size(), big.patch.yarns.size());
}

// A stop set before the relaxation leaves the patch unrelaxed, plied as it is, and
// marked incomplete and not converged.
TEST(Weave, StopsDuringTheRelaxation) {
    const std::atomic<bool> stop{true};
    WeaveOptions options;
    options.stop = &stop;
    const Weave w = weave(builtin_draft("plain"), options);
    EXPECT_FALSE(w.complete);
    EXPECT_EQ(w.plies.size(), w.patch.yarns.size());
    EXPECT_FALSE(w.relax.converged);
    EXPECT_EQ(w.relax.iterations, 0);
}

// A stop set during the relaxation (here by its progress callback, after 5 steps) keeps
// the patch at the energy of its last accepted step; every step is reported, its energy
// never above the one before.
TEST(Weave, StopKeepsTheBestPatchSoFar) {
    std::atomic<bool> stop{false};
    std::vector<RelaxStep> steps;
    WeaveOptions options;
    options.layout.ends = options.layout.picks = 6;
    options.stop = &stop;
    options.progress = [&](const RelaxStep& s) {
        steps.push_back(s);
        if (steps.size() == 5) stop = true;
    };
    const Weave w = weave(builtin_draft("twill:2/1"), options);
    EXPECT_FALSE(w.complete);
    EXPECT_FALSE(w.relax.converged);
    ASSERT_EQ(steps.size(), 5u);
    for (std::size_t i = 0; i < steps.size(); ++i) {
        EXPECT_EQ(steps[i].iteration, int(i) + 1);
        if (i > 0) {
            EXPECT_LE(steps[i].energy, steps[i - 1].energy);
        }
    }
    EXPECT_EQ(w.relax.energy, steps.back().energy);
    const auto rest = segment_lengths(initial_patch(w.draft, options.layout));
    EXPECT_DOUBLE_EQ(patch_energy(w.patch, rest, options.relax, nullptr), w.relax.energy);
    EXPECT_EQ(w.plies.size(), w.patch.yarns.size());
}

// Relaxed cloth has smooth plies: built-in weaves, and a dense satin whose flattened
// yarns fill 0.8 of their spacing, turn at most 15 degrees per chord (a helix turns
// about 4 to 11), far from a cusp's fold.
TEST(Weave, RelaxedPliesHaveNoCusps) {
    WeaveDraft dense = builtin_draft("satin:5");
    for (double& t : dense.warp_thickness) t = 0.8;
    for (double& t : dense.weft_thickness) t = 0.8;
    for (const WeaveDraft& draft : {builtin_draft("plain"), builtin_draft("twill:2/1"),
                                    builtin_draft("satin:8"), dense}) {
        const Weave w = weave(draft, {});
        ASSERT_TRUE(w.relax.converged) << draft.name;
        EXPECT_LT(sharpest_ply_turn(w.plies), 15 * Pi / 180) << draft.name;
    }
}

// A yarn that kinks (a zigzag of 90-degree corners, sharper than its helix can follow)
// gives plies that fold there: the metric above sees it (about 40 degrees per chord).
TEST(Weave, AKinkedYarnsPliesShowACusp) {
    Patch kinked;
    kinked.lattice_a = Eigen::Vector3d(2, 0, 0);
    kinked.lattice_b = Eigen::Vector3d(0, 4, 0);
    PatchYarn& yarn = kinked.yarns.emplace_back();
    yarn.half_width = yarn.half_height = 0.5;
    yarn.period = kinked.lattice_b;
    for (int k = 0; k < 32; ++k) {
        const double y = 0.125 * k,
                     phase = std::fmod(y, 2.0);  // corners at y = 0, 1, ...
        yarn.points.emplace_back(0, y, phase < 1 ? phase : 2 - phase);
    }
    EXPECT_GT(sharpest_ply_turn(ply_patch(kinked, {})), 30 * Pi / 180);
}

// Its sampling is checked.
TEST(Weave, SharpestPlyTurnRejectsBadSampling) {
    WeaveOptions options;
    options.relax_patch = false;
    const Weave w = weave(builtin_draft("plain"), options);
    EXPECT_THROW((void)sharpest_ply_turn(w.plies, 0), Error);
    EXPECT_THROW((void)sharpest_ply_turn(w.plies, 65), Error);
}

}  // namespace
}  // namespace loom::yarn
