#include "arguments.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include <loom/core/error.h>

namespace loom::app {

namespace {

/// \p text as a decimal integer of type T (an optional leading '-', then digits only),
/// or nothing when it is not one or does not fit T.
template <typename T>
std::optional<T> parse_decimal(const std::string& text) {
    T value{};
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (text.empty() || ec != std::errc() || ptr != end) return std::nullopt;
    return value;
}

/// Why \p text is not a finite number (std::stod syntax, all of it), or "" when it is;
/// the number is left in \p value.
std::string not_a_finite_number(const std::string& text, double& value) {
    std::size_t used = 0;
    try {
        value = std::stod(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (text.empty() || used != text.size())
        return fmt::format("'{}' is not a number", text);
    if (!std::isfinite(value)) return fmt::format("'{}' is not a finite number", text);
    return {};
}

/// How --help shows an integer range: "[1, 512]", or ">= 1" up to the type's limit.
std::string range_description(std::int64_t min, std::int64_t max) {
    if (max == k_int_max || max == std::numeric_limits<std::int64_t>::max())
        return fmt::format(">= {}", min);
    return fmt::format("[{}, {}]", min, max);
}

}  // namespace

std::vector<double> parse_list(const std::string& text, const std::string& flag) {
    std::vector<double> values;
    std::stringstream in(text);
    for (std::string item; std::getline(in, item, ',');) {
        double v = 0;
        const std::string why = not_a_finite_number(item, v);
        require(why.empty(), why, flag);
        values.push_back(v);
    }
    require(!values.empty() && text.back() != ',',
            fmt::format("'{}' is not a list of numbers", text), flag);
    return values;
}

RGB parse_rgb(const std::string& text, const std::string& flag) {
    std::vector<double> v = parse_list(text, flag);
    require(v.size() == 1 || v.size() == 3,
            fmt::format("expected one value or R,G,B, got '{}'", text), flag);
    return v.size() == 1 ? RGB(Float(v[0])) : RGB(Float(v[0]), Float(v[1]), Float(v[2]));
}

yarn::Density parse_density(const std::string& text) {
    const std::vector<double> v = parse_list(text, "--density");
    require(v.size() == 1 || v.size() == 2,
            fmt::format("expected threads per cm, or ENDS,PICKS per cm, got '{}'", text),
            "--density");
    const yarn::Density d{v[0], v.back()};
    yarn::validate(d);  // 0 too: the library's "the draft's own" is no density to ask for
    return d;
}

CLI::Validator finite_number() {
    return CLI::Validator(
        [](std::string& text) -> std::string {
            double v = 0;
            return not_a_finite_number(text, v);
        },
        "FINITE", "finite number");
}

CLI::Validator integer_in(std::int64_t min, std::int64_t max) {
    return CLI::Validator(
        [min, max](std::string& text) -> std::string {
            const std::optional<std::int64_t> v = parse_decimal<std::int64_t>(text);
            if (!v || *v < min || *v > max)
                return fmt::format("'{}' is not an integer in [{}, {}]", text, min, max);
            return {};
        },
        range_description(min, max), "integer in range");
}

CLI::Validator seed_value() {
    return CLI::Validator(
        [](std::string& text) -> std::string {
            if (!parse_decimal<std::uint64_t>(text))
                return fmt::format("a seed is an integer in [0, {}], got '{}'",
                                   std::numeric_limits<std::uint64_t>::max(), text);
            return {};
        },
        "SEED", "seed");
}

}  // namespace loom::app
