#include <cstdio>
#include <filesystem>
#include <ios>
#include <new>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/core/error_line.h>

namespace loom {

namespace {

/// The length of the well-formed UTF-8 sequence that starts \p text at \p i (RFC 3629:
/// no overlong forms, no surrogates, nothing above U+10FFFF), or 0 if none does. The C1
/// controls U+0080 to U+009F count as not well-formed: terminals may act on them.
std::size_t utf8_sequence(std::string_view text, std::size_t i) {
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
    const unsigned char lead = byte(i);
    std::size_t length = 0;
    unsigned char low = 0x80, high = 0xBF;  // the range of the second byte
    if (lead >= 0xC2 && lead <= 0xDF) {
        length = 2;
        if (lead == 0xC2) low = 0xA0;
    } else if (lead >= 0xE0 && lead <= 0xEF) {
        length = 3;
        if (lead == 0xE0) low = 0xA0;
        if (lead == 0xED) high = 0x9F;
    } else if (lead >= 0xF0 && lead <= 0xF4) {
        length = 4;
        if (lead == 0xF0) low = 0x90;
        if (lead == 0xF4) high = 0x8F;
    } else {
        return 0;
    }
    if (i + length > text.size()) return 0;
    if (byte(i + 1) < low || byte(i + 1) > high) return 0;
    for (std::size_t k = 2; k < length; ++k)
        if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
    return length;
}

/// "filesystem error: cannot create directories: Not a directory [/a/b]" ->
/// "cannot create directories: Not a directory".
std::string filesystem_operation(const std::filesystem::filesystem_error& e) {
    std::string_view text = e.what();
    constexpr std::string_view prefix = "filesystem error: ";
    if (text.starts_with(prefix)) text.remove_prefix(prefix.size());
    if (const std::size_t bracket = text.find(" ["); bracket != std::string_view::npos)
        text = text.substr(0, bracket);
    return std::string(text);
}

}  // namespace

std::string printable(std::string_view text, bool keep_newlines) {
    std::string out;
    out.reserve(text.size());
    for (std::size_t i = 0; i < text.size();) {
        const auto c = static_cast<unsigned char>(text[i]);
        if ((c >= 0x20 && c < 0x7F) || (c == '\n' && keep_newlines)) {
            out += char(c);
            ++i;
            continue;
        }
        if (c >= 0x80) {
            if (const std::size_t n = utf8_sequence(text, i)) {
                out.append(text.substr(i, n));
                i += n;
                continue;
            }
        }
        switch (c) {
            case '\n':
                out += "\\n";
                break;
            case '\r':
                out += "\\r";
                break;
            case '\t':
                out += "\\t";
                break;
            case '\0':
                out += "\\0";
                break;
            case 0x1B:
                out += "\\e";
                break;
            default:
                out += fmt::format("\\x{:02x}", c);
        }
        ++i;
    }
    return out;
}

std::string describe(const std::exception& e) {
    if (const auto* error = dynamic_cast<const Error*>(&e)) return error->text();
    if (const auto* fs = dynamic_cast<const std::filesystem::filesystem_error*>(&e)) {
        std::string where = fs->path1().string();
        if (!fs->path2().empty()) where += " -> " + fs->path2().string();
        return Error(filesystem_operation(*fs), where).text();
    }
    if (dynamic_cast<const std::bad_alloc*>(&e))
        return "out of memory (the input asks for more memory than this machine has)";
    if (dynamic_cast<const std::ios_base::failure*>(&e))
        return fmt::format("input/output error: {}", e.what());
    return fmt::format("internal error: {} (a bug in Loom: please report it)", e.what());
}

std::string describe(const std::exception_ptr& e) {
    if (!e) return "internal error: no exception (a bug in Loom: please report it)";
    try {
        std::rethrow_exception(e);
    } catch (const std::exception& x) {
        return describe(x);
    } catch (...) {
        return "internal error: unknown exception (a bug in Loom: please report it)";
    }
}

void print_error(std::string_view text) {
    const std::string line = "loom: error: " + printable(text) + "\n";
    std::fwrite(line.data(), 1, line.size(), stderr);
    std::fflush(stderr);
}

}  // namespace loom
