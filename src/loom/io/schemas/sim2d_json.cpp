#include <cmath>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/io/schemas/json_read.h>
#include <loom/io/schemas/sim2d_json.h>

namespace loom::io {

nlohmann::ordered_json sim2d_to_json(const sim2d::Sim2dParams& p,
                                     const std::string& fibers_label,
                                     const sim2d::Sim2dRun& run) {
    using nlohmann::ordered_json;
    const bool random = p.fibers == sim2d::FiberSource::Random;
    ordered_json params = {
        {"fibers", fibers_label},
        {"thread_radius", p.fibers == sim2d::FiberSource::Given ? p.given.boundary_radius
                                                                : p.thread_radius},
        {"fiber_radii", random ? p.fiber_radii : std::vector<double>{}},
        {"gap", p.gap},
        {"attempts", p.attempts},
        {"configs", p.effective_configs()},
        {"rays", p.rays},
        {"eta", p.eta},
        {"sigma_a", p.sigma_a},
        {"theta_i_deg", p.theta_i_deg},
        {"bins", p.bins},
        {"seed", p.seed},
        {"include_unscattered", p.include_unscattered},
        {"max_interactions", p.max_interactions},
    };
    const bool rough = p.theta_bins > 0;
    if (rough) {
        params["theta_bins"] = p.theta_bins;
        params["roughness"] = p.roughness;
    }
    ordered_json results = ordered_json::array();
    for (const sim2d::Sim2dResult& r : run.results) {
        ordered_json j = {
            {"fiber_radius",
             r.fiber_radius ? ordered_json(*r.fiber_radius) : ordered_json()},
            {"theta_i_deg", r.theta_i_deg},
            {"sigma_a", r.sigma_a},
        };
        if (rough) {
            ordered_json rows = ordered_json::array();
            for (int t = 0; t < p.theta_bins; ++t)
                rows.push_back(
                    std::vector<double>(r.intensity.begin() + t * p.bins,
                                        r.intensity.begin() + (t + 1) * p.bins));
            j["intensity"] = std::move(rows);
        } else {
            j["intensity"] = r.intensity;
        }
        if (r.lobes)
            j["lobes"] = {{"R", (*r.lobes)[0]},
                          {"TT", (*r.lobes)[1]},
                          {"TRT", (*r.lobes)[2]},
                          {"higher", (*r.lobes)[3]}};
        j["unscattered"] = r.unscattered;
        j["absorbed"] = r.absorbed;
        j["lost"] = r.lost;
        j["mean_fibers"] = r.mean_fibers;
        j["packing_fraction"] = r.packing_fraction;
        j["rays"] = r.rays;
        results.push_back(std::move(j));
    }
    ordered_json doc = {{"schema", rough ? "loom.sim3d/1" : "loom.sim2d/1"},
                        {"params", params},
                        {"bins", p.bins}};
    if (rough) {
        std::vector<double> theta_edges, phi_edges;
        for (int t = 0; t <= p.theta_bins; ++t)
            theta_edges.push_back(-90 + 180.0 * t / p.theta_bins);
        for (int b = 0; b <= p.bins; ++b) phi_edges.push_back(-180 + 360.0 * b / p.bins);
        doc["theta_bins"] = p.theta_bins;
        doc["theta_edges_deg"] = theta_edges;
        doc["phi_edges_deg"] = phi_edges;
    }
    doc["complete"] = run.complete;
    doc["results"] = std::move(results);
    return doc;
}

Sim2dFile read_sim2d_file(const std::filesystem::path& path) {
    const std::string where = path.string();
    const nlohmann::json doc = read_json_document(path, {"loom.sim2d/1", "loom.sim3d/1"});

    Sim2dFile file;
    if (doc["schema"] == "loom.sim3d/1") {
        file.theta_bins = field<int>(doc, "theta_bins", where);
        if (file.theta_bins < 1 || file.theta_bins > 100000)
            throw Error(
                fmt::format("theta_bins = {} is outside [1, 100000]", file.theta_bins),
                where);
    }
    const nlohmann::json params = field<nlohmann::json>(doc, "params", where);
    file.thread_radius = field<double>(params, "thread_radius", where);
    file.eta = field<double>(params, "eta", where);
    file.bins = field<int>(doc, "bins", where);
    file.complete = field<bool>(doc, "complete", where);
    if (!(file.thread_radius > 0 && std::isfinite(file.thread_radius)))
        throw Error("thread_radius must be positive", where);
    if (!(file.eta > 1 && file.eta <= 4)) throw Error("eta must be in (1, 4]", where);
    if (file.bins < 4 || file.bins > 100000)
        throw Error(fmt::format("bins = {} is outside [4, 100000]", file.bins), where);

    const nlohmann::json results = field<nlohmann::json>(doc, "results", where);
    if (!results.is_array()) throw Error("'results' is not an array", where);
    for (size_t i = 0; i < results.size(); ++i) {
        const std::string at = fmt::format("{}: results[{}]", where, i);
        const nlohmann::json& j = results[i];
        sim2d::Sim2dResult r;
        if (j.contains("fiber_radius") && !j["fiber_radius"].is_null())
            r.fiber_radius = field<double>(j, "fiber_radius", at);
        r.theta_i_deg = field<double>(j, "theta_i_deg", at);
        r.sigma_a = field<double>(j, "sigma_a", at);
        if (file.theta_bins == 0) {
            r.intensity = field<std::vector<double>>(j, "intensity", at);
        } else {
            auto rows = field<std::vector<std::vector<double>>>(j, "intensity", at);
            if (int(rows.size()) != file.theta_bins)
                throw Error(fmt::format("{} intensity rows, the file says {} theta bins",
                                        rows.size(), file.theta_bins),
                            at);
            for (const auto& row : rows) {
                if (int(row.size()) != file.bins)
                    throw Error(
                        fmt::format("an intensity row has {} bins, the file says {}",
                                    row.size(), file.bins),
                        at);
                r.intensity.insert(r.intensity.end(), row.begin(), row.end());
            }
        }
        r.unscattered = optional_field(j, "unscattered", 0.0, at);
        r.absorbed = optional_field(j, "absorbed", 0.0, at);
        r.lost = optional_field(j, "lost", 0.0, at);
        r.mean_fibers = optional_field(j, "mean_fibers", 0.0, at);
        r.packing_fraction = optional_field(j, "packing_fraction", 0.0, at);
        r.rays = optional_field(j, "rays", 0LL, at);
        if (r.fiber_radius && !(*r.fiber_radius > 0 && std::isfinite(*r.fiber_radius)))
            throw Error("fiber_radius must be positive", at);
        if (!(std::abs(r.theta_i_deg) < 90))
            throw Error(
                fmt::format("theta_i_deg = {} is outside (-90, 90)", r.theta_i_deg), at);
        if (!(r.sigma_a >= 0 && std::isfinite(r.sigma_a)))
            throw Error(fmt::format("sigma_a = {} is negative or not finite", r.sigma_a),
                        at);
        if (file.theta_bins == 0 && int(r.intensity.size()) != file.bins)
            throw Error(fmt::format("{} intensity bins, the file says {}",
                                    r.intensity.size(), file.bins),
                        at);
        for (double v : r.intensity)
            if (!(std::isfinite(v) && v >= 0))
                throw Error("negative or non-finite intensity", at);
        file.results.push_back(std::move(r));
    }
    return file;
}

}  // namespace loom::io
