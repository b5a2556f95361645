#include <fstream>

#include <fmt/ranges.h>

#include <loom/io/json_read.h>

namespace loom::io {

nlohmann::json read_json_document(const std::filesystem::path& path,
                                  std::initializer_list<std::string> schemas) {
    const std::string where = path.string();
    std::ifstream in(path);
    if (!in) throw Error("cannot open the file", where);
    nlohmann::json doc;
    try {
        doc = nlohmann::json::parse(in);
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

}  // namespace loom::io
