#include <cmath>

#include <gtest/gtest.h>

#include <loom/core/parallel.h>
#include <loom/yarn/gauss_newton.h>
#include <loom/yarn/relax.h>
#include <loom/yarn/relax_terms.h>

namespace loom::yarn {
namespace {

/// The gradient's derivative along \p v at \p p, by central differences.
Eigen::VectorXd gradient_change(const Patch& p,
                                const std::vector<std::vector<double>>& rest,
                                const RelaxParams& params, const Eigen::VectorXd& v) {
    const Eigen::VectorXd x = detail::patch_vector(p);
    const double eps = 1e-6;
    Patch plus = p, minus = p;
    detail::set_patch_vector(x + eps * v, plus);
    detail::set_patch_vector(x - eps * v, minus);
    std::vector<double> gp, gm;
    detail::patch_energy(plus, rest, params, &gp, nullptr);
    detail::patch_energy(minus, rest, params, &gm, nullptr);
    return (Eigen::Map<Eigen::VectorXd>(gp.data(), x.size())
            - Eigen::Map<Eigen::VectorXd>(gm.data(), x.size()))
           / (2 * eps);
}

// At a relaxed patch the Gauss-Newton Hessian is what it drops short of the true one:
// the contacts' curvature, bending's large-angle terms and compressed segments' cross
// stiffness, all small there. So its product with a vector agrees with finite
// differences of the exact gradient to within a few percent.
TEST(GaussNewton, HessianProductMatchesFiniteDifferencesAtEquilibrium) {
    PatchLayout layout;
    layout.flatness = 0.4;
    Patch p = initial_patch(builtin_draft("satin:5"), layout);
    const std::vector<std::vector<double>> rest = segment_lengths(p);
    RelaxParams params;
    params.solver = RelaxParams::Solver::Lbfgs;
    params.tolerance = 1e-4;
    relax(p, rest, params);
    std::vector<detail::Touch> touches;
    std::vector<double> g0;
    detail::patch_energy(p, rest, params, &g0, &touches);
    ASSERT_GT(touches.size(), 40u);
    const detail::GaussNewtonHessian h(p, rest, params, touches);
    const Eigen::VectorXd x = detail::patch_vector(p);
    for (int trial = 0; trial < 3; ++trial) {
        Eigen::VectorXd v(x.size());
        for (long i = 0; i < v.size(); ++i) v[i] = std::sin(1.7 * double(i) + trial);
        Eigen::VectorXd hv;
        h.apply(v, hv);
        const Eigen::VectorXd fd = gradient_change(p, rest, params, v);
        EXPECT_LT((hv - fd).norm(), 0.05 * fd.norm())
            << "trial " << trial << ": " << (hv - fd).norm() / fd.norm();
        // The preconditioner inverts the Hessian's own-yarn blocks: positive definite.
        Eigen::VectorXd z;
        h.precondition(hv, z);
        EXPECT_GT(z.dot(hv), 0);
    }
}

/// With each contact's exact Hessian, the product is exact but for bending's small-angle
// model and the dropped cross stiffness of compressed segments: without bending, on a
// satin of threads as thick as their spacing, whose flattened neighbours touch side by
// side (node against segment),
// it matches finite differences of the gradient to 1e-3.
TEST(GaussNewton, ExactContactHessianMatchesFiniteDifferences) {
    WeaveDraft draft = builtin_draft("satin:5");
    for (double& t : draft.warp_thickness) t = 1.0;
    for (double& t : draft.weft_thickness) t = 1.0;
    Patch p = initial_patch(draft, PatchLayout{});
    const std::vector<std::vector<double>> rest = segment_lengths(p);
    RelaxParams params;
    params.max_iterations = 30;
    relax(p, rest, params);
    params.bend = 0;
    std::vector<detail::Touch> touches;
    std::vector<double> g0;
    detail::patch_energy(p, rest, params, &g0, &touches);
    bool side = false, crossing = false;
    for (const detail::Touch& t : touches) {
        const bool same =
            p.yarns[std::size_t(t.a.yarn)].warp == p.yarns[std::size_t(t.b.yarn)].warp;
        side = side || same;
        crossing = crossing || !same;
    }
    ASSERT_TRUE(side && crossing);
    const detail::GaussNewtonHessian h(p, rest, params, touches, 0, true);
    const Eigen::VectorXd x = detail::patch_vector(p);
    Eigen::VectorXd v(x.size());
    for (long i = 0; i < v.size(); ++i) v[i] = std::sin(1.7 * double(i));
    Eigen::VectorXd hv;
    h.apply(v, hv);
    const Eigen::VectorXd fd = gradient_change(p, rest, params, v);
    EXPECT_LT((hv - fd).norm(), 1e-3 * fd.norm()) << (hv - fd).norm() / fd.norm();
}

// A satin whose threads are \p thickness of their 1 mm spacing, sections fitted to it.
Patch dense_satin(double thickness) {
    WeaveDraft draft = builtin_draft("satin:5");
    for (double& t : draft.warp_thickness) t = thickness;
    for (double& t : draft.weft_thickness) t = thickness;
    return initial_patch(draft, PatchLayout{});
}

// Both solvers find the same equilibrium where it is stable: a 2/2 twill of round yarns
// (the built-in threads, half their spacing) and a 5-shaft satin of threads 0.8 of it,
// flattened to fit, whose neighbours touch side by side.
TEST(GaussNewton, ReachesTheEquilibriumOfLbfgs) {
    WeaveDraft twill = builtin_draft("twill:2/2");
    PatchLayout layout;
    layout.ends = layout.picks = 8;
    for (const Patch& start : {initial_patch(twill, layout), dense_satin(0.8)}) {
        Patch newton = start, lbfgs = start;
        RelaxParams params;
        const RelaxReport a = relax(newton, params);
        params.solver = RelaxParams::Solver::Lbfgs;
        params.max_iterations = 20000;
        const RelaxReport b = relax(lbfgs, params);
        ASSERT_TRUE(a.converged);
        ASSERT_TRUE(b.converged);
        EXPECT_NEAR(a.energy, b.energy, 1e-7 * b.energy);
        EXPECT_LT(a.iterations, b.iterations / 4);
        EXPECT_GE(min_clearance(newton), 0.97);
    }
}

// No step moves a node farther than the thinnest yarn's half-width (here the wefts',
// 0.1 mm), even from a layout as violent as round warps as thick as their spacing, whose
// crossings overlap by most of a yarn: unbounded, the first steps move nodes 0.104 mm,
// and a direction along which the model is nearly flat would fling them across the patch.
TEST(GaussNewton, StepsMoveNoNodeFartherThanAHalfWidth) {
    WeaveDraft draft = builtin_draft("satin:5");
    for (double& t : draft.warp_thickness) t = 1.0;
    for (double& t : draft.weft_thickness) t = 0.2;
    PatchLayout layout;
    layout.flatness = 1;
    const Patch start = initial_patch(draft, layout);
    Patch before = start;
    double largest = 0;
    for (int n = 1; n <= 8; ++n) {
        Patch after = start;
        RelaxParams params;
        params.max_iterations = n;
        (void)relax(after, params);
        for (std::size_t y = 0; y < after.yarns.size(); ++y)
            for (std::size_t k = 0; k < after.yarns[y].points.size(); ++k)
                largest = std::max(largest,
                                   (after.yarns[y].points[k] - before.yarns[y].points[k])
                                       .lpNorm<Eigen::Infinity>());
        before = after;
    }
    EXPECT_GT(largest, 0.05);  // the yarns do move far
    EXPECT_LE(largest, 0.1 + 1e-12);
}

// The symmetric layout of a 5-shaft satin relaxes to a saddle, with either solver: both
// stop there (the same energy), and nudged by 1e-4 mm the patch falls to an equilibrium
// 0.23 % lower.
TEST(GaussNewton, FiveShaftSatinLayoutRelaxesToASaddle) {
    const Patch start = dense_satin(0.5);
    const std::vector<std::vector<double>> rest = segment_lengths(start);
    RelaxParams params;
    Patch newton = start;
    const RelaxReport a = relax(newton, rest, params);
    params.solver = RelaxParams::Solver::Lbfgs;
    params.max_iterations = 20000;
    Patch lbfgs = start;
    const RelaxReport b = relax(lbfgs, rest, params);
    int i = 0;
    for (PatchYarn& y : newton.yarns)
        for (Eigen::Vector3d& x : y.points) {
            x += 1e-4
                 * Eigen::Vector3d(std::sin(12.9898 * i), std::sin(78.233 * i),
                                   std::sin(37.719 * i));
            ++i;
        }
    const RelaxReport c = relax(newton, rest, RelaxParams{});
    ASSERT_TRUE(a.converged && b.converged && c.converged);
    EXPECT_NEAR(a.energy, b.energy, 1e-7 * b.energy);
    EXPECT_LT(c.energy, a.energy * (1 - 2e-3));
}

// The Gauss-Newton solver's parallel parts write disjoint entries and its sums run in a
// fixed order: the same patch, to the bit, at one and two threads.
TEST(GaussNewton, SamePatchAtOneAndTwoThreads) {
    Patch one = dense_satin(0.8), two = one;
    set_thread_count(1);
    relax(one, RelaxParams{});
    set_thread_count(2);
    relax(two, RelaxParams{});
    set_thread_count(0);
    for (std::size_t y = 0; y < one.yarns.size(); ++y)
        for (std::size_t k = 0; k < one.yarns[y].points.size(); ++k)
            ASSERT_EQ(one.yarns[y].points[k], two.yarns[y].points[k]) << y << " " << k;
}

// Threads thick for their spacing flatten just enough to interlace (section_room), thin
// ones stay round, and a flatness given overrides both.
TEST(SectionRoom, FlattensOnlyThreadsTooThickToInterlaceRound) {
    const Patch thin = dense_satin(0.5);
    EXPECT_EQ(thin.yarns[0].half_height, thin.yarns[0].half_width);
    const Patch thick = dense_satin(0.9);
    EXPECT_NEAR(thick.yarns[0].half_width + thick.yarns[0].half_height,
                1 / std::sqrt(3.0), 1e-12);
    EXPECT_LT(thick.yarns[0].half_height, 0.3 * thick.yarns[0].half_width);
    WeaveDraft draft = builtin_draft("plain");
    // Warp ends twice their spacing leave a weft passing between them no room at all:
    // the flattest section allowed. The warps, between thin picks, have the room
    // p / sqrt(3) - w of those.
    draft.warp_thickness = {2, 2};
    const Patch jammed = initial_patch(draft, PatchLayout{});
    EXPECT_DOUBLE_EQ(jammed.yarns.back().half_height,
                     0.1 * jammed.yarns.back().half_width);
    EXPECT_NEAR(jammed.yarns[0].half_height, 1 / std::sqrt(3.0) - 0.25, 1e-12);
    PatchLayout layout;
    layout.flatness = 0.7;
    const Patch given = initial_patch(draft, layout);
    EXPECT_DOUBLE_EQ(given.yarns[0].half_height, 0.7 * given.yarns[0].half_width);
}

}  // namespace
}  // namespace loom::yarn
