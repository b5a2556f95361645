// The named parameter vectors of the fiber models (parameters.h, for_each_param in
// chiang.h and thread.h) and the model list of bcsdf.h: names unique and where they
// belong, pack / unpack inverse to each other, every search box inside what the model's
// constructor accepts and around its default.

#include <algorithm>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include <gtest/gtest.h>

#include <loom/fiber/bcsdf.h>

namespace loom::fiber {

namespace {

using Thread = ThreadParams<double, 3>;
using Chiang = ChiangParams<double, 3>;

Thread eq5_thread() {
    Thread t;
    t.scale.form = ScaleForm::Eq5;
    return t;
}

/// Distinct values strictly inside each free parameter's box.
template <typename P>
std::vector<double> inside_values(const P& params) {
    std::vector<double> x;
    const std::vector<ParamInfo> infos = free_parameters(params);
    for (std::size_t i = 0; i < infos.size(); ++i)
        x.push_back(infos[i].lo
                    + (infos[i].hi - infos[i].lo) * double(i + 1)
                          / double(infos.size() + 2));
    return x;
}

template <typename P>
void expect_round_trip(P params) {
    const std::vector<double> x = inside_values(params);
    unpack(params, std::span<const double>(x));
    EXPECT_EQ(pack(params), x);
    // A second set into a copy of the first: every value moves, none stays behind.
    P other = params;
    std::vector<double> y = x;
    for (double& v : y) v *= 0.5;
    unpack(other, std::span<const double>(y));
    EXPECT_EQ(pack(other), y);
    unpack(other, std::span<const double>(x));
    EXPECT_EQ(pack(other), pack(params));
}

template <typename P>
void expect_names_unique(const P& params) {
    const std::vector<std::string> names = parameter_names(params);
    EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
    EXPECT_EQ(names.size(), std::size_t(free_parameter_count(params)));
}

/// Each free parameter at either end of its box, the others at \p params: the model
/// constructs, in double and in Float (the box lies in its valid range), and the
/// default lies in the box.
template <typename P>
void expect_boxes_valid(const P& params) {
    P copy = params;
    for_each_free_param(copy, [&](const ParamInfo& info, const double& value) {
        EXPECT_LE(info.lo, value) << info.name;
        EXPECT_GE(info.hi, value) << info.name;
        EXPECT_GT(info.rate, 0) << info.name;
        for (double end : {info.lo, info.hi}) {
            P at_end = params;
            ASSERT_TRUE(set_param(at_end, info.name, end));
            EXPECT_NO_THROW(model_of_t<P>{at_end}) << info.name << " = " << end;
            // At the renderer's precision too: a bound such as 0.01 is below itself
            // once rounded to a float (an inversion that ended on one threw).
            EXPECT_NO_THROW(make_bcsdf(at_end)) << info.name << " = " << end;
        }
    });
}

}  // namespace

TEST(NamedParameters, ThreadNamesAreUniqueInTheInversionsOrder) {
    expect_names_unique(Thread{});
    expect_names_unique(eq5_thread());
    EXPECT_EQ(
        parameter_names(Thread{}),
        (std::vector<std::string>{"sigma_a_r", "sigma_a_g", "sigma_a_b", "alpha_0",
                                  "alpha_1", "alpha_2", "beta_0", "beta_1", "beta_2",
                                  "tilt", "lambda_0", "lambda_1", "lambda_2"}));
    const std::vector<std::string> eq5 = parameter_names(eq5_thread());
    EXPECT_EQ(
        std::vector<std::string>(eq5.begin() + 10, eq5.end()),
        (std::vector<std::string>{"r0a", "r0b", "r0c", "r1a", "r2a", "r2b", "r2c"}));
    static_assert(free_parameter_count(Thread{}) == 13);
}

TEST(NamedParameters, ChiangNamesAreUnique) {
    expect_names_unique(Chiang{});
    EXPECT_EQ(parameter_names(Chiang{}),
              (std::vector<std::string>{"sigma_a_r", "sigma_a_g", "sigma_a_b", "beta_m",
                                        "beta_n", "alpha"}));
}

TEST(NamedParameters, GreyAbsorptionIsOneParameterNamedSigmaA) {
    ThreadParams<double, 1> t;
    EXPECT_TRUE(set_param(t, "sigma_a", 0.25));
    EXPECT_EQ(t.sigma_a[0], 0.25);
    EXPECT_FALSE(set_param(t, "sigma_a_r", 0.25));
}

TEST(NamedParameters, PackThenUnpackGivesTheSameParameters) {
    expect_round_trip(Thread{});
    expect_round_trip(eq5_thread());
    expect_round_trip(Chiang{});
}

TEST(NamedParameters, UnpackRejectsAVectorOfAnotherSize) {
    Thread t;
    const std::vector<double> x(12, 0.5);
    EXPECT_THROW(unpack(t, std::span<const double>(x)), Error);
}

TEST(NamedParameters, NamesSetTheFieldsTheyName) {
    Thread t;
    ASSERT_TRUE(set_param(t, "sigma_a_g", 0.7));
    ASSERT_TRUE(set_param(t, "alpha_1", 0.42));
    ASSERT_TRUE(set_param(t, "beta_2", 0.13));
    ASSERT_TRUE(set_param(t, "lambda_0", 0.31));
    ASSERT_TRUE(set_param(t, "tilt", -2.5));
    EXPECT_EQ(t.tilt, -2.5);
    EXPECT_EQ(t.sigma_a[1], 0.7);
    EXPECT_EQ(t.beta_m[1], 0.42);
    EXPECT_EQ(t.beta_n[2], 0.13);
    EXPECT_EQ(t.scale.lambda[0], 0.31);
    Thread e = eq5_thread();
    ASSERT_TRUE(set_param(e, "r2b", 7.0));
    EXPECT_EQ(e.scale.r2b, 7.0);
    EXPECT_FALSE(set_param(e, "lambda_0", 0.3));  // not a parameter of the eq. 5 form
    Chiang c;
    ASSERT_TRUE(set_param(c, "alpha", -3.0));
    EXPECT_EQ(c.alpha, -3.0);
}

TEST(NamedParameters, EtaIsFixedAndOnlyTheTransmittedLobesAreAttenuated) {
    for (const Thread& t : {Thread{}, eq5_thread()}) {
        Thread copy = t;
        std::vector<std::string> attenuated;
        bool eta_visited = false;
        for_each_param(copy, [&](const ParamInfo& info, const double&) {
            if (info.name == "eta") {
                eta_visited = true;
                EXPECT_TRUE(has_flag(info.flags, ParamFlags::Fixed));
            }
            if (has_flag(info.flags, ParamFlags::Attenuated))
                attenuated.emplace_back(info.name);
        });
        EXPECT_TRUE(eta_visited);
        const std::vector<std::string> names = parameter_names(t);
        EXPECT_EQ(std::count(names.begin(), names.end(), "eta"), 0);
        const std::vector<std::string> want =
            t.scale.form == ScaleForm::Constant
                ? std::vector<std::string>{"lambda_1", "lambda_2"}
                : std::vector<std::string>{};
        EXPECT_EQ(attenuated, want);
    }
}

TEST(NamedParameters, EveryBoxHoldsTheDefaultAndLiesInTheModelsRange) {
    expect_boxes_valid(Thread{});
    expect_boxes_valid(eq5_thread());
    expect_boxes_valid(Chiang{});
}

TEST(NamedParameters, ParametersBuildTheirModel) {
    static_assert(std::is_same_v<model_of_t<Thread>, ThreadBcsdf<double, 3>>);
    static_assert(
        std::is_same_v<model_of_t<ChiangParams<float, 1>>, ChiangBcsdf<float, 1>>);
    Thread t;
    t.sigma_a = Spectrum<double, 3>(0.25, 0.5, 1.0);
    const Bcsdf model = make_bcsdf(t);
    using Model = ThreadBcsdf<Float, 3>;
    ASSERT_TRUE(std::holds_alternative<Model>(model));
    EXPECT_EQ(std::get<Model>(model).params().sigma_a[2], Float(1.0));
}

TEST(Bcsdf, TheModelListNamesEveryAlternativeOnce) {
    std::vector<std::string> names;
    for_each_model([&](auto model) { names.emplace_back(decltype(model)::type::name); });
    EXPECT_EQ(names.size(), std::variant_size_v<Bcsdf>);
    EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
    EXPECT_EQ(model_names(), "hair or thread");
}

}  // namespace loom::fiber
