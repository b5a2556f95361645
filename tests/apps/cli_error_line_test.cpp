// The command line's one error line, whatever bytes the input put into the message.

#include <string>

#include <gtest/gtest.h>

#include "support/cli_run.h"
#include "support/temp_dir.h"

namespace loom::test {
namespace {

using namespace std::string_literals;

bool has_control_bytes(const std::string& line) {
    for (std::size_t i = 0; i + 1 < line.size(); ++i)  // all but the final newline
        if (static_cast<unsigned char>(line[i]) < 0x20 || line[i] == 0x7f) return true;
    return false;
}

TEST(CliErrorLine, TerminalEscapesFromAFileAreShownNotObeyed) {
    const TempDir dir("cli_error_escapes");
    const auto circles = dir.write("circles.txt", "0 0 1\n1 \x1b[31m2\r 3\n");
    const CliRun r = run_loom("sim2d --fibers " + circles.string() + " --rays 100 --out "
                              + (dir.path() / "o.json").string());
    expect_one_line_error(r, "'1 \\e[31m2\\r 3'");
    EXPECT_FALSE(has_control_bytes(r.err)) << r.err;
    EXPECT_NE(r.err.find("circles.txt:2)"), std::string::npos) << r.err;
}

TEST(CliErrorLine, ANulInAHeaderKeepsTheRestOfTheLine) {
    const TempDir dir("cli_error_nul");
    dir.write("m.ply", "ply\nformat binary_little_endian 1.0\nfo\0o bar\nend_header\n"s);
    const auto scene = dir.write("s.xml", R"(<scene version="3.0.0">
  <sensor type="perspective"><float name="fov" value="40"/>
    <film type="hdrfilm"><integer name="width" value="8"/>
      <integer name="height" value="8"/></film></sensor>
  <shape type="ply"><string name="filename" value="m.ply"/></shape>
</scene>)");
    const CliRun r = run_loom("render " + scene.string() + " --out "
                              + (dir.path() / "o.exr").string());
    expect_one_line_error(r, "'fo\\0o bar' (");
    EXPECT_NE(r.err.find("m.ply:3)"), std::string::npos) << r.err;
}

TEST(CliErrorLine, AFileThatOpensButCannotBeReadIsAnError) {
    const CliRun r = run_loom("render /proc/self/mem");
    expect_one_line_error(r, "/proc/self/mem");
}

TEST(CliErrorLine, AFileSystemFailureNamesItsPath) {
    const TempDir dir("cli_error_fs");
    const auto file = dir.write("file", "x");
    // A directory asked for below a regular file cannot be made.
    const CliRun r =
        run_loom("weave --pattern plain --out " + (file / "sub" / "p.json").string());
    expect_one_line_error(r, file.string());
}

}  // namespace
}  // namespace loom::test
