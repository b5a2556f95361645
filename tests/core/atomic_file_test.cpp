#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <loom/core/atomic_file.h>
#include <loom/core/error.h>

namespace loom {

namespace fs = std::filesystem;

namespace {
std::string read(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

struct TempDir {
    fs::path path =
        fs::temp_directory_path()
        / ("loom_atomic_"
           + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_"
           + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    TempDir() { fs::create_directories(path); }
    ~TempDir() { fs::remove_all(path); }
};
}  // namespace

TEST(AtomicFile, WritesAndReplacesLeavingNoTemporary) {
    TempDir dir;
    fs::path file = dir.path / "result.json";
    write_file_atomic(file, "first");
    EXPECT_EQ(read(file), "first");
    write_file_atomic(file, std::string(100000, 'x'));
    EXPECT_EQ(read(file), std::string(100000, 'x'));
    int entries = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.path)) ++entries;
    EXPECT_EQ(entries, 1);
}

TEST(AtomicFile, MissingDirectoryIsAnErrorNamingThePath) {
    TempDir dir;
    fs::path file = dir.path / "no" / "such" / "dir.json";
    try {
        write_file_atomic(file, "x");
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.where(), file.string());
    }
    EXPECT_FALSE(fs::exists(file));
}

TEST(AtomicFile, FailedWriteKeepsTheOldFile) {
    TempDir dir;
    fs::path file = dir.path / "keep.txt";
    write_file_atomic(file, "old");
    // A directory where the temporary file would go makes the write fail.
    fs::path tmp = file;
    tmp += ".tmp." + std::to_string(::getpid());
    fs::create_directory(tmp);
    EXPECT_THROW(write_file_atomic(file, "new"), Error);
    EXPECT_EQ(read(file), "old");
}

TEST(AtomicFile, RefusesWhatIsNotARegularFileLeavingItInPlace) {
    TempDir dir;
    // A pipe stands for a device node such as /dev/full: it must stay what it is.
    const fs::path fifo = dir.path / "pipe";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
    for (const fs::path& target : {fifo, dir.path}) {
        try {
            write_file_atomic(target, "x");
            FAIL() << "no error for " << target;
        } catch (const Error& e) {
            EXPECT_EQ(e.where(), target.string());
            EXPECT_NE(
                e.message().find(target == fifo ? "not a regular file" : "directory"),
                std::string::npos)
                << e.message();
        }
    }
    EXPECT_TRUE(fs::is_fifo(fifo));
    int entries = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.path)) ++entries;
    EXPECT_EQ(entries, 1);  // no temporary left behind
}

TEST(AtomicFile, CheckOutputFileAcceptsNewNamesAndFilesAndLeavesNothing) {
    TempDir dir;
    check_output_file(dir.path / "new.png");
    write_file_atomic(dir.path / "old.png", "old");
    check_output_file(dir.path / "old.png");
    EXPECT_EQ(read(dir.path / "old.png"), "old");
    int entries = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.path)) ++entries;
    EXPECT_EQ(entries, 1);
}

TEST(AtomicFile, CheckOutputFileNamesWhatAndWhy) {
    TempDir dir;
    const fs::path missing = dir.path / "no" / "plot.png";
    try {
        check_output_file(missing, "the plot");
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.message(), "cannot write the plot: No such file or directory");
        EXPECT_EQ(e.where(), missing.string());
    }
    try {
        check_output_file(dir.path, "the plot");
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.message(), "cannot write the plot: it is a directory");
    }
}

}  // namespace loom
