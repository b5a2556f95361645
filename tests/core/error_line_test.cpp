#include <filesystem>
#include <new>
#include <stdexcept>
#include <string>
#include <system_error>

#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/core/error_line.h>

namespace loom {

using namespace std::string_literals;

TEST(Printable, KeepsPrintableAsciiAndUtf8) {
    EXPECT_EQ(printable("scene.xml:12 a\\b"), "scene.xml:12 a\\b");
    // é, 日本, U+1F9F5 (spool of thread): two-, three- and four-byte sequences.
    const std::string utf8 = "caf\xc3\xa9 \xe6\x97\xa5\xe6\x9c\xac \xf0\x9f\xa7\xb5";
    EXPECT_EQ(printable(utf8), utf8);
}

TEST(Printable, EscapesControlBytesIncludingNul) {
    EXPECT_EQ(printable("fo\0o"s), "fo\\0o");
    EXPECT_EQ(printable("a\nb\r\tc"), "a\\nb\\r\\tc");
    EXPECT_EQ(printable("\x1b[31mred"), "\\e[31mred");
    EXPECT_EQ(printable("\x07\x7f"), "\\x07\\x7f");
}

TEST(Printable, EscapesBytesThatAreNotWellFormedUtf8) {
    EXPECT_EQ(printable("\xff"), "\\xff");
    EXPECT_EQ(printable("end\xc3"), "end\\xc3");                       // cut sequence
    EXPECT_EQ(printable("\xc0\x80"), "\\xc0\\x80");                    // overlong NUL
    EXPECT_EQ(printable("\xed\xa0\x80"), "\\xed\\xa0\\x80");           // surrogate
    EXPECT_EQ(printable("\xf4\x90\x80\x80"), "\\xf4\\x90\\x80\\x80");  // > U+10FFFF
    EXPECT_EQ(printable("\xc2\x9b"), "\\xc2\\x9b");                    // C1 control (CSI)
    EXPECT_EQ(printable("\xc3(x"), "\\xc3(x");                         // bad continuation
}

TEST(Printable, KeepsNewlinesOnlyWhenAsked) {
    EXPECT_EQ(printable("a\nb\x1b", true), "a\nb\\e");
    EXPECT_EQ(printable("a\nb", false), "a\\nb");
}

TEST(Describe, LoomErrorIsWhatAndWhere) {
    EXPECT_EQ(describe(Error("bad value", "file.json:3")), "bad value (file.json:3)");
}

TEST(Describe, FilesystemErrorNamesOperationCauseAndPath) {
    const std::filesystem::filesystem_error e(
        "cannot create directories", "/proc/x",
        std::make_error_code(std::errc::not_a_directory));
    EXPECT_EQ(describe(e), "cannot create directories: Not a directory (/proc/x)");
}

TEST(Describe, OtherExceptionsSayWhatTheyAre) {
    EXPECT_EQ(describe(std::bad_alloc()).rfind("out of memory", 0), 0u);
    EXPECT_EQ(describe(std::logic_error("oops")).rfind("internal error: oops", 0), 0u);
    EXPECT_EQ(describe(std::make_exception_ptr(42)).rfind("internal error", 0), 0u);
    EXPECT_EQ(describe(std::make_exception_ptr(Error("x", "y"))), "x (y)");
}

TEST(PrintError, WritesExactlyOneWholeLine) {
    testing::internal::CaptureStderr();
    print_error(describe(Error("unknown PLY header line 'fo\0o\r\n'"s, "mesh.ply:3")));
    const std::string out = testing::internal::GetCapturedStderr();
    EXPECT_EQ(out, "loom: error: unknown PLY header line 'fo\\0o\\r\\n' (mesh.ply:3)\n");
}

}  // namespace loom
