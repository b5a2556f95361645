#include <gtest/gtest.h>

#include <loom/core/error.h>

namespace loom {

TEST(Error, JoinsWhatAndWhere) {
    Error e("beta_m = 2 is outside [0.01, 1]", "chiang fiber");
    EXPECT_STREQ(e.what(), "beta_m = 2 is outside [0.01, 1] (chiang fiber)");
    EXPECT_EQ(e.message(), "beta_m = 2 is outside [0.01, 1]");
    EXPECT_EQ(e.where(), "chiang fiber");
}

TEST(Error, WhereIsOptional) {
    Error e("no input");
    EXPECT_STREQ(e.what(), "no input");
    EXPECT_TRUE(e.where().empty());
}

TEST(Error, RequireThrowsOnlyWhenFalse) {
    EXPECT_NO_THROW(require(true, "unused"));
    try {
        require(false, "bad value", "file.json:3");
        FAIL() << "require(false) did not throw";
    } catch (const Error& e) {
        EXPECT_EQ(e.where(), "file.json:3");
    }
}

}  // namespace loom
