#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/io/formats/circles_file.h>

namespace loom::io {

namespace {
std::filesystem::path write(const std::string& name, const std::string& text) {
    auto p = std::filesystem::temp_directory_path()
             / ("loom_circles_" + std::to_string(::getpid()) + "_" + name);
    std::ofstream(p) << text;
    return p;
}
std::string error_of(const std::filesystem::path& p, std::optional<double> R = {}) {
    try {
        read_circles_file(p, R);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}
}  // namespace

TEST(CirclesFile, ReadsCirclesCommentsAndBlankLines) {
    auto p = write("ok.txt", "# measured\n0 0 1\n\n  2.5 0 1   # right\r\n-2.5 0 1\n");
    sim2d::CrossSection s = read_circles_file(p, std::nullopt);
    ASSERT_EQ(s.fibers.size(), 3u);
    EXPECT_EQ(s.fibers[1].x, 2.5);
    EXPECT_DOUBLE_EQ(s.boundary_radius, 3.5);  // encloses every fiber
    EXPECT_EQ(read_circles_file(p, 10.0).boundary_radius, 10);
    std::filesystem::remove(p);
}

TEST(CirclesFile, ErrorsNameTheFileAndLine) {
    auto bad = write("bad.txt", "0 0 1\n1 2\n");
    EXPECT_NE(error_of(bad).find(bad.string() + ":2"), std::string::npos)
        << error_of(bad);
    auto extra = write("extra.txt", "0 0 1 7\n");
    EXPECT_NE(error_of(extra).find(":1"), std::string::npos);
    auto negative = write("neg.txt", "0 0 -1\n");
    EXPECT_NE(error_of(negative).find("r > 0"), std::string::npos);
    auto overlap = write("overlap.txt", "0 0 1\n0.5 0 1\n");
    EXPECT_NE(error_of(overlap).find("overlap"), std::string::npos);
    auto outside = write("outside.txt", "5 0 1\n");
    EXPECT_NE(error_of(outside, 3.0).find("not inside"), std::string::npos);
    auto huge = write("huge.txt", "0 0 1\n1e18 0 1\n");
    EXPECT_NE(error_of(huge).find("1e+18 is out of range: expected a number in "
                                  "[-1e+15, 1e+15] ("
                                  + huge.string() + ":2)"),
              std::string::npos)
        << error_of(huge);
    EXPECT_NE(error_of("/proc/self/mem").find("cannot read the file"), std::string::npos);
    auto empty = write("empty.txt", "# nothing\n");
    EXPECT_NE(error_of(empty).find("no circles"), std::string::npos);
    EXPECT_NE(error_of("/no/such/file.txt").find("cannot open"), std::string::npos);
    for (auto& p : {bad, extra, negative, overlap, outside, huge, empty})
        std::filesystem::remove(p);
}

}  // namespace loom::io
