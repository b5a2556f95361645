#include "arguments.h"

#include <sstream>

#include <fmt/format.h>

#include <loom/core/error.h>

namespace loom::app {

std::vector<double> parse_list(const std::string& text, const std::string& flag) {
    std::vector<double> values;
    std::stringstream in(text);
    for (std::string item; std::getline(in, item, ',');) {
        std::size_t used = 0;
        double v = 0;
        try {
            v = std::stod(item, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        require(used == item.size() && !item.empty(),
                fmt::format("'{}' is not a number", item), flag);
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

double shortest(Float x) {
    return std::stod(fmt::format("{}", x));
}

}  // namespace loom::app
