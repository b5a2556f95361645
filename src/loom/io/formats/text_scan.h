#pragma once

// Internal to loom_io: text-scanning helpers shared by the file readers (curve text,
// OBJ and PLY, WIF, scene building). Not part of the module's interface.

#include <algorithm>
#include <charconv>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <loom/render/accel.h>

namespace loom::io::detail {

/// \brief The largest magnitude of a coordinate, scale, translation, matrix entry or
/// radius that the readers of io accept (docs/capture.md's +-1e15), the same as the
/// renderer's bound on world coordinates (render::k_max_coordinate): beyond it, float
/// arithmetic on a scene overflows or is left without precision.
inline constexpr double k_max_magnitude = render::k_max_coordinate;

/// \brief The whole of \p path, read as bytes; throws Error("cannot open the file",
/// path) when it cannot be opened and Error("cannot read the file", path) when reading
/// fails (a directory, a device or a /proc file that refuses to be read).
std::string read_file(const std::filesystem::path& path);

/// \brief \p v, which is \p what (a field, a value as written); throws Error("<what> is
/// out of range: expected a number in [-1e+15, 1e+15]", \p where) when |v| >
/// k_max_magnitude or v is NaN.
double bounded(double v, std::string_view what, const std::string& where);

/// \brief Throws Error(\p what) at "<file>:<line>".
[[noreturn]] void fail_at(const std::string& file, int line, const std::string& what);

/// \brief The lines of a text one by one, without their "\n" or "\r\n", counted from 1.
///
/// A text that ends in "\n" has no empty line after it; the text is not copied and
/// must outlive the Lines.
class Lines {
public:
    explicit Lines(std::string_view text) : m_text(text) {}

    /// \brief The next line, or nullopt after the last one.
    std::optional<std::string_view> next();
    /// \brief The number of the line next() returned last (0 before the first).
    int number() const { return m_number; }
    /// \brief What follows the line next() returned last.
    std::string_view rest() const {
        return m_text.substr(std::min(m_pos, m_text.size()));
    }

private:
    std::string_view m_text;
    std::size_t m_pos = 0;
    int m_number = 0;
};

/// \brief The words of \p line: its non-empty runs of characters other than those in
/// \p separators (by default spaces and tabs).
std::vector<std::string_view> split_words(std::string_view line,
                                          std::string_view separators = " \t");

/// \brief \p word as a T (std::from_chars syntax plus an optional leading '+'), all of
/// it; nullopt when it is not one or is out of T's range.
template <typename T>
std::optional<T> to_number(std::string_view word) {
    if (word.size() > 1 && word[0] == '+') word.remove_prefix(1);
    T value{};
    const char* end = word.data() + word.size();
    auto [ptr, ec] = std::from_chars(word.data(), end, value);
    if (ec != std::errc() || ptr != end) return std::nullopt;
    return value;
}

/// \brief \p word (as to_number reads it) as a finite float within k_max_magnitude;
/// throws Error at "<file>:<line>" ("expected a number, found '<word>'", "<word> is not
/// a finite float" or bounded's message) otherwise.
float finite_float(std::string_view word, const std::string& file, int line);

/// \brief \p s in lower case (ASCII).
std::string lower(std::string s);

}  // namespace loom::io::detail
