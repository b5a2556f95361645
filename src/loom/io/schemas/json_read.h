#pragma once

#include <array>
#include <charconv>
#include <filesystem>
#include <initializer_list>
#include <string>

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

/// The field \p key of \p j as a V; throws Error (at \p where) if missing or mistyped.
template <typename V>
V field(const nlohmann::json& j, const char* key, const std::string& where) {
    auto it = j.find(key);
    if (it == j.end()) throw Error(fmt::format("missing field '{}'", key), where);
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
