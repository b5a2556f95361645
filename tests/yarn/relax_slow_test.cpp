// Relaxation of the other built-in weaves (seconds each: the slow label).

#include <cctype>
#include <ostream>
#include <string>

#include <gtest/gtest.h>

#include <loom/yarn/relax.h>

namespace loom::yarn {
namespace {

/// A pattern and a patch size that holds whole repeats of it.
struct Weave {
    const char* pattern;
    int size;
};

/// How the test names print a weave (by default its bytes, a pointer among them).
void PrintTo(const Weave& weave, std::ostream* os) {
    *os << weave.pattern << ' ' << weave.size;
}

class RelaxWeave : public ::testing::TestWithParam<Weave> {};

TEST_P(RelaxWeave, EnergyDecreasesAndYarnsStayApart) {
    PatchLayout layout;
    layout.ends = layout.picks = GetParam().size;
    Patch p = initial_patch(builtin_draft(GetParam().pattern), layout);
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
                         ::testing::Values(Weave{"twill:2/2", 8}, Weave{"twill:2/1:s", 6},
                                           Weave{"satin:5", 5}),
                         [](const ::testing::TestParamInfo<Weave>& weave) {
                             // A name of letters, digits and underscores that says the
                             // weave (the default printed the struct's bytes).
                             std::string name = weave.param.pattern;
                             for (char& c : name)
                                 if (!std::isalnum(static_cast<unsigned char>(c)))
                                     c = '_';
                             return name + "_" + std::to_string(weave.param.size);
                         });

}  // namespace
}  // namespace loom::yarn
