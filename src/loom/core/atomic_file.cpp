#include <cerrno>
#include <cstring>
#include <string>

#include <fcntl.h>
#include <unistd.h>

#include <loom/core/atomic_file.h>
#include <loom/core/error.h>

namespace loom {

void write_file_atomic(const std::filesystem::path& path, std::string_view contents) {
    const std::string where = path.string();
    std::filesystem::path tmp = path;
    tmp += ".tmp." + std::to_string(::getpid());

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

}  // namespace loom
