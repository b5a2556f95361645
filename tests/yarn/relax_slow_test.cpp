// Relaxation of the other built-in weaves (seconds each: the slow label).

#include <gtest/gtest.h>

#include <loom/yarn/relax.h>

namespace loom::yarn {
namespace {

class RelaxWeave : public ::testing::TestWithParam<const char*> {};

TEST_P(RelaxWeave, EnergyDecreasesAndYarnsStayApart) {
    PatchLayout layout;
    layout.ends = 6;
    layout.picks = 6;
    Patch p = initial_patch(builtin_draft(GetParam()), layout);
    RelaxParams params;
    params.max_iterations = 3000;
    RelaxReport r = relax(p, params);
    ASSERT_FALSE(r.energies.empty());
    EXPECT_LT(r.energy, r.initial_energy);
    for (std::size_t i = 1; i < r.energies.size(); ++i)
        EXPECT_LE(r.energies[i], r.energies[i - 1]) << i;
    EXPECT_LT(r.residual, 1e-3)
        << "largest force after " << r.iterations << " iterations";
    EXPECT_GE(min_clearance(p), 1 - 1e-2);
}

INSTANTIATE_TEST_SUITE_P(BuiltIns, RelaxWeave,
                         ::testing::Values("twill:2/2", "twill:2/1:s", "satin:5"));

}  // namespace
}  // namespace loom::yarn
