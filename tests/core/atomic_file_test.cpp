#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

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

}  // namespace loom
