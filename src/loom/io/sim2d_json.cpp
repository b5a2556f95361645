#include <loom/io/sim2d_json.h>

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
    ordered_json results = ordered_json::array();
    for (const sim2d::Sim2dResult& r : run.results) {
        ordered_json j = {
            {"fiber_radius",
             r.fiber_radius ? ordered_json(*r.fiber_radius) : ordered_json()},
            {"theta_i_deg", r.theta_i_deg},
            {"sigma_a", r.sigma_a},
            {"intensity", r.intensity},
        };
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
    return {{"schema", "loom.sim2d/1"},
            {"params", params},
            {"bins", p.bins},
            {"complete", run.complete},
            {"results", results}};
}

}  // namespace loom::io
