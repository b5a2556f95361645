#include <atomic>
#include <vector>

#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/core/parallel.h>
#include <loom/core/rng.h>

namespace loom {

namespace {
/// A per-unit random reduction combined in unit order, as every Loom estimator does.
double ordered_random_sum(std::uint64_t units) {
    std::vector<double> partial(units);
    parallel_for(units, [&](std::uint64_t unit) {
        Rng rng(123, unit);
        double s = 0;
        for (int i = 0; i < 1000; ++i) s += rng.uniform_double();
        partial[unit] = s;
    });
    double total = 0;
    for (double p : partial) total += p;
    return total;
}
}  // namespace

TEST(ParallelFor, VisitsEveryUnitExactlyOnce) {
    std::vector<std::atomic<int>> visits(1000);
    parallel_for(visits.size(), [&](std::uint64_t unit) { visits[unit]++; });
    for (const auto& v : visits) EXPECT_EQ(v.load(), 1);
}

TEST(ParallelFor, ZeroUnitsIsANoOp) {
    bool called = false;
    parallel_for(0, [&](std::uint64_t) { called = true; });
    EXPECT_FALSE(called);
}

TEST(ParallelFor, ResultIsIndependentOfThreadCount) {
    set_thread_count(1);
    EXPECT_EQ(thread_count(), 1);
    double one = ordered_random_sum(97);
    set_thread_count(2);
    double two = ordered_random_sum(97);
    set_thread_count(0);
    double all = ordered_random_sum(97);
    EXPECT_EQ(one, two);  // bitwise
    EXPECT_EQ(one, all);
}

TEST(ParallelFor, NegativeThreadCountIsAnError) {
    EXPECT_THROW(set_thread_count(-1), Error);
}

}  // namespace loom
