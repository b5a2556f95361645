#include <cmath>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/serve/cloth_settings.h>

namespace loom::serve {

namespace {

constexpr const char* k_where = "settings";

double number(const nlohmann::json& v, const std::string& key, double lo, double hi) {
    require(v.is_number(), fmt::format("'{}' must be a number", key), k_where);
    const double x = v.get<double>();
    require(std::isfinite(x) && x >= lo && x <= hi,
            fmt::format("'{}' = {} is outside [{}, {}]", key, x, lo, hi), k_where);
    return x;
}

std::string text(const nlohmann::json& v, const std::string& key) {
    require(v.is_string() && !v.get<std::string>().empty()
                && v.get<std::string>().size() <= 200,
            fmt::format("'{}' must be a non-empty string of at most 200 bytes", key),
            k_where);
    return v.get<std::string>();
}

std::array<double, 3> tint(const nlohmann::json& v, const std::string& key) {
    require(v.is_array() && v.size() == 3,
            fmt::format("'{}' must be three numbers in (0, 1]", key), k_where);
    std::array<double, 3> t{};
    for (std::size_t c = 0; c < 3; ++c) {
        t[c] = number(v[c], key, 0, 1);
        require(t[c] > 0, fmt::format("'{}' must be three numbers in (0, 1]", key),
                k_where);
    }
    return t;
}

}  // namespace

ClothSettings updated(const ClothSettings& base, const nlohmann::json& patch) {
    require(patch.is_object(), "the settings must be a JSON object", k_where);
    ClothSettings s = base;
    for (const auto& [key, v] : patch.items()) {
        if (key == "pattern") {
            s.pattern = text(v, key);
        } else if (key == "density") {
            // N, or [ends, picks], threads per cm.
            if (v.is_array()) {
                require(v.size() == 2, "'density' must be N or [ends, picks]", k_where);
                s.ends_per_cm = number(v[0], key, 1, 500);
                s.picks_per_cm = number(v[1], key, 1, 500);
            } else {
                s.ends_per_cm = s.picks_per_cm = number(v, key, 1, 500);
            }
        } else if (key == "thickness") {
            s.thickness = number(v, key, 0.05, 1.5);
        } else if (key == "warp") {
            s.warp = text(v, key);
        } else if (key == "weft") {
            s.weft = text(v, key);
        } else if (key == "warp_tint") {
            s.warp_tint = tint(v, key);
        } else if (key == "weft_tint") {
            s.weft_tint = tint(v, key);
        } else if (key == "view") {
            const std::string view = text(v, key);
            require(view == "cylinder" || view == "flat",
                    fmt::format("'view' is 'cylinder' or 'flat', not '{}'", view),
                    k_where);
            s.flat = view == "flat";
        } else if (key == "light_turn") {
            s.light_turn_deg = number(v, key, -180, 180);
        } else if (key == "res") {
            s.res = int(number(v, key, 32, 768));
        } else {
            throw Error(fmt::format("unknown setting '{}'", key), k_where);
        }
    }
    return s;
}

nlohmann::json to_json(const ClothSettings& s) {
    return {{"pattern", s.pattern},
            {"density", {s.ends_per_cm, s.picks_per_cm}},
            {"thickness", s.thickness},
            {"warp", s.warp},
            {"weft", s.weft},
            {"warp_tint", s.warp_tint},
            {"weft_tint", s.weft_tint},
            {"view", s.flat ? "flat" : "cylinder"},
            {"light_turn", s.light_turn_deg},
            {"res", s.res}};
}

}  // namespace loom::serve
