#include <cmath>
#include <sstream>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/io/formats/circles_file.h>
#include <loom/io/formats/text_scan.h>

namespace loom::io {

sim2d::CrossSection read_circles_file(const std::filesystem::path& path,
                                      std::optional<double> boundary_radius) {
    const std::string file = path.string();
    const std::string text = detail::read_file(path);
    detail::Lines lines(text);
    sim2d::CrossSection section;
    while (const std::optional<std::string_view> next = lines.next()) {
        const int line_no = lines.number();
        std::string line(next->substr(0, next->find('#')));
        std::istringstream fields(line);
        std::string first;
        if (!(fields >> first)) continue;  // blank
        fields.clear();
        fields.seekg(0);
        double x, y, r;
        std::string extra;
        bool ok = bool(fields >> x >> y >> r) && !(fields >> extra);
        require(ok && std::isfinite(x) && std::isfinite(y) && std::isfinite(r) && r > 0,
                "expected 'x y r' with finite numbers and r > 0, got '" + line + "'",
                fmt::format("{}:{}", file, line_no));
        for (double v : {x, y, r})
            detail::bounded(v, fmt::format("{:g}", v),
                            fmt::format("{}:{}", file, line_no));
        section.fibers.push_back({x, y, r});
    }
    require(!section.fibers.empty(), "no circles in the file", file);
    double enclosing = 0;
    for (const sim2d::Circle& c : section.fibers)
        enclosing = std::max(enclosing, std::hypot(c.x, c.y) + c.r);
    section.boundary_radius = boundary_radius.value_or(enclosing);
    sim2d::validate(section, file);
    return section;
}

}  // namespace loom::io
