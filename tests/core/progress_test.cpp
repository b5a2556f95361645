#include <algorithm>
#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <loom/core/parallel.h>
#include <loom/core/progress.h>

namespace loom {

// Under ctest standard error is a pipe, not a terminal: the bar must stay silent there so
// that logs and redirected output are clean.
TEST(ProgressBar, SilentWhenStderrIsNotATerminal) {
    ::testing::internal::CaptureStderr();
    {
        ProgressBar bar("work", 1000);
        parallel_for(1000, [&](std::uint64_t) { bar.advance(); });
    }
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

TEST(ProgressBar, LineShowsPercentageAndEta) {
    std::string half = progress_line("furnace", 0.5, 10.0, false);
    EXPECT_NE(half.find("furnace ["), std::string::npos);
    EXPECT_NE(half.find(" 50.0%"), std::string::npos);
    EXPECT_NE(half.find("ETA 10s"), std::string::npos);  // as long again as so far
    EXPECT_NE(half.find("[===============               ]"), std::string::npos);

    std::string done = progress_line("furnace", 1.0, 125.0, true);
    EXPECT_NE(done.find("100.0% 2m05s"), std::string::npos);
    EXPECT_EQ(done.find("ETA"), std::string::npos);
}

// The observer (how the Python module reports progress) sees a silent bar too: counts
// that never exceed the total and grow, and the total at the end, with the bar's label;
// bars made after it is removed report nothing.
TEST(ProgressBar, TheObserverSeesEveryBarUpToItsEnd) {
    std::mutex m;
    std::vector<std::uint64_t> seen;
    std::string label;
    set_progress_observer(
        [&](const std::string& l, std::uint64_t done, std::uint64_t total) {
            std::lock_guard lock(m);
            EXPECT_EQ(total, 20u);
            label = l;
            seen.push_back(done);
        });
    {
        ProgressBar bar("weave", 20);
        for (int i = 0; i < 20; ++i) {
            bar.advance();
            std::this_thread::sleep_for(std::chrono::milliseconds(15));
        }
    }
    set_progress_observer({});
    ASSERT_GE(seen.size(), 2u);  // about every 100 ms over 300 ms, and the end
    EXPECT_EQ(label, "weave");
    EXPECT_EQ(seen.back(), 20u);
    EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
    const std::size_t calls = seen.size();
    {
        ProgressBar bar("after", 5);
        bar.advance(5);
    }
    EXPECT_EQ(seen.size(), calls);
}

}  // namespace loom
