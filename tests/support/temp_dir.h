#pragma once

// A scratch directory of a test's own, removed with everything in it.

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

namespace loom::test {

class TempDir {
public:
    /// /tmp/loom_<name>_<pid>, emptied first.
    explicit TempDir(const std::string& name)
        : m_path(std::filesystem::temp_directory_path()
                 / ("loom_" + name + "_" + std::to_string(::getpid()))) {
        std::filesystem::remove_all(m_path);
        std::filesystem::create_directories(m_path);
    }
    ~TempDir() { std::filesystem::remove_all(m_path); }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;

    const std::filesystem::path& path() const { return m_path; }

    /// Writes \p text to the file \p name in the directory and returns its path.
    std::filesystem::path write(const std::string& name, const std::string& text) const {
        std::filesystem::path p = m_path / name;
        std::ofstream(p, std::ios::binary) << text;
        return p;
    }

private:
    std::filesystem::path m_path;
};

}  // namespace loom::test
