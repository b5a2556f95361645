#include <cerrno>
#include <cstring>
#include <string>
#include <system_error>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <loom/core/atomic_file.h>
#include <loom/core/error.h>

namespace loom {

namespace {

/// Throws Error `cannot write <what>: ...` unless \p path is a regular file (following
/// links) or does not exist.
void require_regular_or_new(const std::filesystem::path& path, std::string_view what) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) return;  // a new name (or a dangling link)
    const std::string prefix = "cannot write " + std::string(what) + ": ";
    if (S_ISDIR(st.st_mode)) throw Error(prefix + "it is a directory", path.string());
    if (!S_ISREG(st.st_mode))
        throw Error(prefix
                        + "it exists and is not a regular file (a device, a pipe or a "
                          "socket), which Loom does not replace",
                    path.string());
}

/// The temporary file beside \p path that write_file_atomic renames over it.
std::filesystem::path temporary_beside(const std::filesystem::path& path) {
    std::filesystem::path tmp = path;
    tmp += ".tmp." + std::to_string(::getpid());
    return tmp;
}

}  // namespace

void write_file_atomic(const std::filesystem::path& path, std::string_view contents) {
    const std::string where = path.string();
    require_regular_or_new(path, "the file");
    const std::filesystem::path tmp = temporary_beside(path);

    int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0)
        throw Error(std::string("cannot create file: ") + std::strerror(errno), where);

    auto fail = [&](const char* step) {
        std::string reason = std::strerror(errno);
        ::close(fd);
        ::unlink(tmp.c_str());
        throw Error(std::string("cannot ") + step + " file: " + reason, where);
    };
    const char* data = contents.data();
    std::size_t left = contents.size();
    while (left > 0) {
        ssize_t n = ::write(fd, data, left);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) fail("write");
        data += n;
        left -= std::size_t(n);
    }
    if (::fsync(fd) != 0) fail("flush");
    if (::close(fd) != 0) {
        ::unlink(tmp.c_str());
        throw Error(std::string("cannot close file: ") + std::strerror(errno), where);
    }
    if (::rename(tmp.c_str(), path.c_str()) != 0) {
        std::string reason = std::strerror(errno);
        ::unlink(tmp.c_str());
        throw Error("cannot rename temporary file into place: " + reason, where);
    }
}

void check_output_file(const std::filesystem::path& path, std::string_view what) {
    require_regular_or_new(path, what);
    // The temporary file write_file_atomic would make, made and removed: every reason
    // the directory refuses a new file (missing, read-only, not a directory) shows here.
    const std::filesystem::path probe = temporary_beside(path);
    const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0) {
        if (errno == EEXIST) return;  // this process's own temporary: writable
        throw Error("cannot write " + std::string(what) + ": " + std::strerror(errno),
                    path.string());
    }
    ::close(fd);
    ::unlink(probe.c_str());
}

void make_output_directory(const std::filesystem::path& dir) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (!ec && !std::filesystem::is_directory(dir, ec))
        ec = std::make_error_code(std::errc::not_a_directory);
    if (ec) throw Error("cannot make the directory: " + ec.message(), dir.string());
    if (::access(dir.c_str(), W_OK | X_OK) != 0)
        throw Error(
            std::string("cannot write into the directory: ") + std::strerror(errno),
            dir.string());
}

}  // namespace loom
