#include <fmt/ranges.h>

#include <loom/io/formats/text_scan.h>
#include <loom/io/schemas/json_read.h>

namespace loom::io {

nlohmann::json read_json_document(const std::filesystem::path& path,
                                  std::initializer_list<std::string> schemas) {
    const std::string where = path.string();
    const std::string text = detail::read_file(path);
    // The parser reports each value's depth (0 for the document itself): deeper ones
    // end the parse before anything that walks the document recursively meets them.
    const nlohmann::json::parser_callback_t limit_depth =
        [&](int depth, nlohmann::json::parse_event_t, nlohmann::json&) {
            if (depth >= k_max_json_depth)
                throw Error(
                    fmt::format("nesting deeper than {} levels", k_max_json_depth),
                    where);
            return true;
        };
    nlohmann::json doc;
    try {
        doc = nlohmann::json::parse(text, limit_depth);
    } catch (const nlohmann::json::parse_error& e) {
        throw Error(fmt::format("not valid JSON (byte {})", e.byte), where);
    } catch (const nlohmann::json::out_of_range&) {
        throw Error("not valid JSON (a number overflows a double)", where);
    }
    const nlohmann::json schema =
        doc.is_object() ? doc.value("schema", nlohmann::json()) : nlohmann::json();
    for (const std::string& s : schemas)
        if (schema == s) return doc;
    throw Error(fmt::format("not a {} file (schema field)", fmt::join(schemas, " or ")),
                where);
}

std::array<double, 3> number_triple(const nlohmann::json& j, const char* key,
                                    const std::string& where) {
    const nlohmann::json v = field<nlohmann::json>(j, key, where);
    if (!v.is_array() || v.size() != 3)
        throw Error(fmt::format("field '{}' must hold 3 numbers", key), where);
    return field<std::array<double, 3>>(j, key, where);
}

}  // namespace loom::io
