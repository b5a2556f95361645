#include <array>
#include <cmath>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/io/schemas/fit_json.h>
#include <loom/io/schemas/json_read.h>

namespace loom::io {

using nlohmann::ordered_json;

namespace {

ordered_json bound(double x) {
    return std::isfinite(x) ? ordered_json(x) : ordered_json();
}

}  // namespace

ordered_json fit_to_json(const std::vector<fit::FitResult>& results,
                         const std::vector<fit::TargetGroup>& groups,
                         const fit::FitOptions& options, const FitRunInfo& info) {
    ordered_json fits = ordered_json::array();
    for (const fit::FitResult& r : results) {
        const fit::TargetGroup& g = groups[size_t(r.group)];
        ordered_json params = ordered_json::object(), bounds = ordered_json::object();
        for (size_t i = 0; i < r.parameters.size(); ++i) {
            params[r.parameters[i].name] = r.values[i];
            bounds[r.parameters[i].name] = {bound(r.parameters[i].lo),
                                            bound(r.parameters[i].hi)};
        }
        ordered_json angles = ordered_json::array();
        for (const fit::AngleFit& a : r.angles) {
            ordered_json curve;
            if (a.theta_bins > 0) {
                const size_t n = a.curve.size() / size_t(a.theta_bins);
                curve = ordered_json::array();
                for (size_t t = 0; t < size_t(a.theta_bins); ++t)
                    curve.push_back(
                        std::vector<double>(a.curve.begin() + long(t * n),
                                            a.curve.begin() + long((t + 1) * n)));
            } else {
                curve = a.curve;
            }
            angles.push_back({{"theta_i_deg", a.theta_i_deg},
                              {"relative_l2", a.relative_l2},
                              {"max_abs", a.max_abs},
                              {"curve", curve}});
        }
        fits.push_back({{"fiber_radius",
                         g.fiber_radius ? ordered_json(*g.fiber_radius) : ordered_json()},
                        {"sigma_a", g.sigma_a},
                        {"parameters", params},
                        {"bounds", bounds},
                        {"loss", r.loss},
                        {"iterations", r.iterations},
                        {"converged", r.converged},
                        {"restart", r.restart},
                        {"seconds", r.seconds},
                        {"angles", angles}});
    }
    return {{"schema", "loom.fit/1"},
            {"model", fit::model_name(options.model)},
            {"mode", options.joint ? "joint" : "per-angle"},
            {"target", info.target},
            {"options",
             {{"loss", "relative-l2"},
              {"eta", options.eta},
              {"heights", options.heights},
              {"restarts", options.restarts},
              {"max_iterations", options.adam.max_iterations},
              {"seed", options.seed}}},
            {"complete", info.complete},
            {"seconds", info.seconds},
            {"fits", fits}};
}

ordered_json thread_to_json(const fiber::ThreadParams<double, 3>& t,
                            const ordered_json& source) {
    const fiber::ScaleFactors<double>& s = t.scale;
    ordered_json scale =
        s.form == fiber::ScaleForm::Constant
            ? ordered_json{{"form", "constant"}, {"lambda", s.lambda}}
            : ordered_json{{"form", "eq5"}, {"r0a", s.r0a}, {"r0b", s.r0b},
                           {"r0c", s.r0c},  {"r1a", s.r1a}, {"r2a", s.r2a},
                           {"r2b", s.r2b},  {"r2c", s.r2c}};
    return {{"schema", "loom.thread/1"},
            {"model", fiber::ThreadBcsdf<double, 3>::name},
            {"eta", t.eta},
            {"sigma_a", {t.sigma_a[0], t.sigma_a[1], t.sigma_a[2]}},
            {"alpha", t.beta_m},
            {"beta", t.beta_n},
            {"tilt_deg", t.tilt},
            {"scale", scale},
            {"source", source}};
}

fiber::ThreadParams<double, 3> read_thread_file(const std::filesystem::path& path) {
    return thread_from_json(read_json_document(path, {"loom.thread/1"}), path.string());
}

fiber::ThreadParams<double, 3> thread_from_json(const nlohmann::json& doc,
                                                const std::string& where) {
    const std::string model = optional_field<std::string>(doc, "model", "thread", where);
    if (model != "thread")
        throw Error(fmt::format("holds a fiber of model '{}', not a thread BCSDF", model),
                    where);
    fiber::ThreadParams<double, 3> t;
    t.eta = field<double>(doc, "eta", where);
    auto sigma = number_triple(doc, "sigma_a", where);
    t.sigma_a = Spectrum<double, 3>(sigma[0], sigma[1], sigma[2]);
    t.beta_m = number_triple(doc, "alpha", where);
    t.beta_n = number_triple(doc, "beta", where);
    t.tilt = optional_field<double>(doc, "tilt_deg", 0.0, where);
    const nlohmann::json scale = field<nlohmann::json>(doc, "scale", where);
    const std::string form = field<std::string>(scale, "form", where);
    if (form == "constant") {
        t.scale.form = fiber::ScaleForm::Constant;
        t.scale.lambda = number_triple(scale, "lambda", where);
    } else if (form == "eq5") {
        t.scale.form = fiber::ScaleForm::Eq5;
        t.scale.r0a = field<double>(scale, "r0a", where);
        t.scale.r0b = field<double>(scale, "r0b", where);
        t.scale.r0c = field<double>(scale, "r0c", where);
        t.scale.r1a = field<double>(scale, "r1a", where);
        t.scale.r2a = field<double>(scale, "r2a", where);
        t.scale.r2b = field<double>(scale, "r2b", where);
        t.scale.r2c = field<double>(scale, "r2c", where);
    } else {
        throw Error(fmt::format("scale form '{}' is neither 'constant' nor 'eq5'", form),
                    where);
    }
    try {
        fiber::ThreadBcsdf<double, 3> check(t);
    } catch (const Error& e) {
        throw Error(e.message(), where);
    }
    return t;
}

}  // namespace loom::io
