#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <iterator>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/io/formats/text_scan.h>

namespace loom::io::detail {

std::string read_file(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error("cannot open the file", path.string());
    // libstdc++'s filebuf throws from a failed read(2) whatever the stream's exception
    // mask; both that and a stream gone bad are one Error.
    std::string bytes;
    try {
        bytes.assign(std::istreambuf_iterator<char>(in),
                     std::istreambuf_iterator<char>());
    } catch (const std::ios_base::failure&) {
        in.setstate(std::ios::badbit);
    }
    if (in.bad()) throw Error("cannot read the file", path.string());
    return bytes;
}

double bounded(double v, std::string_view what, const std::string& where) {
    if (!(std::abs(v) <= k_max_magnitude))
        throw Error(fmt::format("{} is out of range: expected a number in [-{:g}, {:g}]",
                                what, k_max_magnitude, k_max_magnitude),
                    where);
    return v;
}

void fail_at(const std::string& file, int line, const std::string& what) {
    throw Error(what, fmt::format("{}:{}", file, line));
}

std::optional<std::string_view> Lines::next() {
    if (m_pos >= m_text.size()) return std::nullopt;
    const std::size_t end = std::min(m_text.find('\n', m_pos), m_text.size());
    std::string_view line = m_text.substr(m_pos, end - m_pos);
    m_pos = end + 1;
    ++m_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    return line;
}

std::vector<std::string_view> split_words(std::string_view line,
                                          std::string_view separators) {
    std::vector<std::string_view> words;
    std::size_t begin = line.find_first_not_of(separators);
    while (begin != std::string_view::npos) {
        const std::size_t end = line.find_first_of(separators, begin);
        words.push_back(line.substr(begin, end - begin));
        begin = line.find_first_not_of(separators, end);
    }
    return words;
}

float finite_float(std::string_view word, const std::string& file, int line) {
    const std::optional<double> v = to_number<double>(word);
    if (!v) fail_at(file, line, fmt::format("expected a number, found '{}'", word));
    const float f = float(*v);
    if (!std::isfinite(f))
        fail_at(file, line, fmt::format("{} is not a finite float", word));
    return float(bounded(*v, word, fmt::format("{}:{}", file, line)));
}

std::string lower(std::string s) {
    for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

}  // namespace loom::io::detail
