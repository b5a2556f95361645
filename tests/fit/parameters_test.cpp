#include <cmath>

#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/fit/parameters.h>
#include <loom/math/autodiff.h>

namespace loom::fit {
namespace {

const ParameterSpec logit{"beta", 0.3, 0.01, 1, 0.05};
const ParameterSpec log_map{"lambda", 0.7, 0, Infinity, 0.05};
const ParameterSpec shifted_log{"r2b", 2, 1e-3, Infinity, 0.05};
const ParameterSpec identity{"r0a", -4, -Infinity, Infinity, 0.05};

TEST(Parameters, RoundTripThroughTheUnconstrainedVariable) {
    for (const ParameterSpec& spec : {logit, log_map, shifted_log, identity})
        for (double x : {spec.initial,
                         spec.initial * 0.5 + (spec.lo > -Infinity ? spec.lo : 0) * 0.5})
            EXPECT_NEAR(from_unconstrained(spec, to_unconstrained(spec, x)), x,
                        1e-12 * std::max(1.0, std::abs(x)))
                << spec.name;
}

TEST(Parameters, EveryUnconstrainedValueLandsInsideTheBounds) {
    for (const ParameterSpec& spec : {logit, log_map, shifted_log})
        for (double u : {-30.0, -3.0, 0.0, 3.0, 30.0}) {
            double x = from_unconstrained(spec, u);
            EXPECT_GE(x, spec.lo) << spec.name;
            EXPECT_LE(x, spec.hi) << spec.name;
        }
}

TEST(Parameters, DualDerivativeIsTheMapsDerivative) {
    for (const ParameterSpec& spec : {logit, log_map, shifted_log, identity}) {
        double u = to_unconstrained(spec, spec.initial);
        Dual<1> x = from_unconstrained(spec, make_variable<1>(u, 0));
        const double e = 1e-6;
        double fd =
            (from_unconstrained(spec, u + e) - from_unconstrained(spec, u - e)) / (2 * e);
        EXPECT_NEAR(x.derivatives()[0], fd, 1e-7 * std::max(1.0, std::abs(fd)))
            << spec.name;
    }
}

TEST(Parameters, RejectsInitialValuesOnOrOutsideTheBounds) {
    EXPECT_THROW(to_unconstrained(logit, 0.01), Error);
    EXPECT_THROW(to_unconstrained(logit, 1.5), Error);
    EXPECT_THROW(to_unconstrained(log_map, 0), Error);
    EXPECT_THROW(to_unconstrained(identity, std::nan("")), Error);
}

}  // namespace
}  // namespace loom::fit
