#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/io/schemas/fiber_json.h>
#include <loom/io/schemas/fit_json.h>
#include <loom/io/schemas/json_read.h>

namespace loom::io {

namespace {

using ChiangP = fiber::ChiangParams<double, 3>;

nlohmann::ordered_json chiang_to_json(const ChiangP& c,
                                      const nlohmann::ordered_json& source) {
    return {{"schema", "loom.thread/1"},
            {"model", "chiang"},
            {"eta", c.eta},
            {"sigma_a", {c.sigma_a[0], c.sigma_a[1], c.sigma_a[2]}},
            {"beta_m", c.beta_m},
            {"beta_n", c.beta_n},
            {"tilt_deg", c.alpha},
            {"source", source}};
}

ChiangP read_chiang(const nlohmann::json& doc, const std::string& where) {
    ChiangP c;
    c.eta = field<double>(doc, "eta", where);
    const std::array<double, 3> sigma_a = number_triple(doc, "sigma_a", where);
    c.sigma_a = Spectrum<double, 3>(sigma_a[0], sigma_a[1], sigma_a[2]);
    c.beta_m = field<double>(doc, "beta_m", where);
    c.beta_n = field<double>(doc, "beta_n", where);
    c.alpha = optional_field<double>(doc, "tilt_deg", 0.0, where);
    try {
        fiber::ChiangBcsdf<double, 3> check(c);
    } catch (const Error& e) {
        throw Error(e.message(), where);
    }
    return c;
}

}  // namespace

nlohmann::ordered_json fiber_to_json(const inverse::FiberParams& params,
                                     const nlohmann::ordered_json& source) {
    if (const auto* c = std::get_if<ChiangP>(&params)) return chiang_to_json(*c, source);
    return thread_to_json(std::get<fiber::ThreadParams<double, 3>>(params), source);
}

inverse::FiberParams read_fiber_file(const std::filesystem::path& path) {
    return fiber_from_json(read_json_document(path, {"loom.thread/1"}), path.string());
}

inverse::FiberParams fiber_from_json(const nlohmann::json& doc,
                                     const std::string& where) {
    const std::string model = optional_field<std::string>(doc, "model", "thread", where);
    if (model == "chiang") return read_chiang(doc, where);
    require(model == "thread",
            fmt::format("model '{}' is neither 'thread' nor 'chiang'", model), where);
    return thread_from_json(doc, where);
}

}  // namespace loom::io
