#include <fstream>

#include <loom/io/json_read.h>

namespace loom::io {

nlohmann::json read_json_document(const std::filesystem::path& path,
                                  const std::string& schema) {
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
    if (!doc.is_object() || doc.value("schema", nlohmann::json()) != schema)
        throw Error(fmt::format("not a {} file (schema field)", schema), where);
    return doc;
}

}  // namespace loom::io
