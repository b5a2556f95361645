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

}  // namespace loom
