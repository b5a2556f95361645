#pragma once

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <string>
#include <type_traits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <loom/core/error.h>

namespace loom::io {

// Reading Loom's own JSON documents: every failure is an Error naming the file (and the
// place inside it), never a JSON library exception.

/// \brief The deepest nesting of arrays and objects that read_json_document accepts
/// (Loom's documents nest a few levels).
inline constexpr int k_max_json_depth = 100;

/// \brief The JSON document in \p path, which must be an object whose "schema" field is
/// one of \p schemas. Throws Error naming the file for an unreadable file, invalid JSON
/// (including numbers that overflow a double), arrays and objects nested deeper than
/// k_max_json_depth ("nesting deeper than 100 levels") and any other schema.
nlohmann::json read_json_document(const std::filesystem::path& path,
                                  std::initializer_list<std::string> schemas);

/// \brief Whether the number \p v is an integer that an I holds (a float with an integral
/// value counts; converting any other number to I is undefined).
template <typename I>
bool holds_integer(const nlohmann::json& v) {
    using limits = std::numeric_limits<I>;
    if (v.is_number_unsigned())
        return v.get<std::uint64_t>() <= std::uint64_t(limits::max());
    if (v.is_number_integer()) {  // negative: unsigned ones were caught above
        const std::int64_t x = v.get<std::int64_t>();
        return limits::is_signed && x >= std::int64_t(limits::min());
    }
    const double x = v.get<double>();
    const double top = std::ldexp(1.0, limits::digits);  // limits::max() + 1
    return x == std::floor(x) && x < top && x >= (limits::is_signed ? -top : 0.0);
}

/// The field \p key of \p j as a V; throws Error (at \p where) if missing or mistyped
/// (for an integral V also a number that is not an integer V holds).
template <typename V>
V field(const nlohmann::json& j, const char* key, const std::string& where) {
    auto it = j.find(key);
    if (it == j.end()) throw Error(fmt::format("missing field '{}'", key), where);
    if constexpr (std::is_integral_v<V> && !std::is_same_v<V, bool>)
        if (it->is_number() && !holds_integer<V>(*it))
            throw Error(
                fmt::format("field '{}' must be an integer in [{}, {}]", key,
                            std::numeric_limits<V>::min(), std::numeric_limits<V>::max()),
                where);
    try {
        return it->get<V>();
    } catch (const nlohmann::json::exception&) {
        throw Error(fmt::format("field '{}' has the wrong type", key), where);
    }
}

/// \brief The field \p key of \p j in place, not copied (for a document's large arrays);
/// throws Error (at \p where) if missing.
inline const nlohmann::json& member(const nlohmann::json& j, const char* key,
                                    const std::string& where) {
    auto it = j.find(key);
    if (it == j.end()) throw Error(fmt::format("missing field '{}'", key), where);
    return *it;
}

/// An optional field: \p fallback when absent, else it must have the right type.
template <typename V>
V optional_field(const nlohmann::json& j, const char* key, V fallback,
                 const std::string& where) {
    return j.contains(key) ? field<V>(j, key, where) : fallback;
}

/// \brief The field \p key of \p j as exactly three numbers (one per lobe or channel);
/// throws Error (at \p where) otherwise.
std::array<double, 3> number_triple(const nlohmann::json& j, const char* key,
                                    const std::string& where);

/// \brief The double whose shortest decimal text is \p x's, for writing a float into
/// JSON: 0.1f is written 0.1, not 0.100000001.
template <typename T>
double shortest(T x) {
    const std::string text = fmt::format("{}", x);
    double v = 0;
    std::from_chars(text.data(), text.data() + text.size(), v);
    return v;
}

}  // namespace loom::io
