#include <cstddef>
#include <cstdint>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/io/formats/exr_input.h>

namespace loom::io::detail {

namespace {

/// The little-endian 32-bit number at \p i of \p b (which holds 4 bytes there).
std::int32_t le32(std::string_view b, std::size_t i) {
    std::uint32_t v = 0;
    for (int k = 3; k >= 0; --k) v = v << 8 | std::uint8_t(b[i + std::size_t(k)]);
    return std::int32_t(v);
}

}  // namespace

void check_exr_input(std::string_view b, const std::string& where) {
    if (b.size() < 8 || b.substr(0, 4) != "\x76\x2f\x31\x01") return;
    const bool multi_part = (std::uint8_t(b[5]) & 0x10) != 0;  // version bit 12
    std::size_t pos = 8;
    for (;;) {
        // One header: attributes up to a NUL.
        bool empty = true;
        while (pos < b.size() && b[pos] != '\0') {
            empty = false;
            const std::size_t name_end = b.find('\0', pos);
            const std::size_t type_end =
                name_end == b.npos ? b.npos : b.find('\0', name_end + 1);
            if (type_end == b.npos || type_end + 4 > b.size()) return;  // truncated
            const std::int32_t size = le32(b, type_end + 1);
            const std::size_t value = type_end + 5;
            if (size < 0 || std::size_t(size) > b.size() - value)
                throw Error(
                    fmt::format("cannot read the image: corrupt or truncated EXR file "
                                "(attribute at byte {} declares {} bytes; the file has "
                                "{} after it)",
                                pos, size, b.size() - value),
                    where);
            pos = value + std::size_t(size);
        }
        ++pos;  // the NUL
        if (!multi_part || empty || pos >= b.size()) return;
    }
}

}  // namespace loom::io::detail
