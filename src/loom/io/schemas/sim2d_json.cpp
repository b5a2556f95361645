#include <cmath>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/io/schemas/json_read.h>
#include <loom/io/schemas/sim2d_json.h>

namespace loom::io {

namespace {

nlohmann::ordered_json params_to_json(const sim2d::Sim2dParams& p,
                                      const std::string& fibers_label) {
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
    if (p.theta_bins > 0) {
        params["theta_bins"] = p.theta_bins;
        params["roughness"] = p.roughness;
    }
    return params;
}

/// A non-negative integer field.
std::uint64_t count(const nlohmann::json& j, const char* key, const std::string& at) {
    const auto it = j.find(key);
    require(it != j.end() && it->is_number_unsigned(),
            fmt::format("'{}' must be a non-negative integer", key), at);
    return it->get<std::uint64_t>();
}

/// An array of exactly \p n non-negative integers.
std::vector<std::uint64_t> counts(const nlohmann::json& j, const char* key, std::size_t n,
                                  const std::string& at) {
    const auto it = j.find(key);
    require(it != j.end() && it->is_array() && it->size() == n,
            fmt::format("'{}' must be an array of {} counts", key, n), at);
    std::vector<std::uint64_t> v;
    v.reserve(n);
    for (const nlohmann::json& x : *it) {
        require(x.is_number_unsigned(),
                fmt::format("'{}' must hold non-negative integers", key), at);
        v.push_back(x.get<std::uint64_t>());
    }
    return v;
}

/// What a traced tally cannot break: at most \p most rays, of which at most all
/// unscattered; per sigma_a the histogram and the lost energy at most one unit
/// (fixed_scale) per ray; the lobes adding up to the histogram.
void check_sums(const sim2d::SettingTally& t, std::size_t bins, bool lobes,
                std::uint64_t most, const std::string& at) {
    require(t.rays <= most && t.unscattered <= t.rays,
            fmt::format("{} rays ({} unscattered): the parameters give at most {}",
                        t.rays, t.unscattered, most),
            at);
    const std::uint64_t limit = t.rays * std::uint64_t(sim2d::Sim2dTallies::fixed_scale);
    for (std::size_t s = 0; s < t.lost.size(); ++s) {
        std::uint64_t sum = 0;
        auto add = [&](std::uint64_t x) {
            require(x <= limit - sum, "more energy than one unit per ray", at);
            sum += x;
        };
        add(t.lost[s]);
        for (std::size_t b = 0; b < bins; ++b) {
            const std::uint64_t h = t.hist[s * bins + b];
            add(h);
            if (!lobes) continue;
            std::uint64_t rest = h;
            for (int l = 0; l < sim2d::Sim2dTallies::lobes; ++l) {
                const std::uint64_t x =
                    t.lobe_hist[(s * sim2d::Sim2dTallies::lobes + std::size_t(l)) * bins
                                + b];
                require(x <= rest, "the lobes do not add up to the histogram", at);
                rest -= x;
            }
            require(rest == 0, "the lobes do not add up to the histogram", at);
        }
    }
}

}  // namespace

nlohmann::ordered_json sim2d_to_json(const sim2d::Sim2dParams& p,
                                     const std::string& fibers_label,
                                     const sim2d::Sim2dRun& run) {
    using nlohmann::ordered_json;
    const ordered_json params = params_to_json(p, fibers_label);
    const bool rough = p.theta_bins > 0;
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

nlohmann::ordered_json sim2d_part_to_json(const sim2d::Sim2dParams& p,
                                          const std::string& fibers_label,
                                          const sim2d::Sim2dTallies& tallies) {
    using nlohmann::ordered_json;
    ordered_json settings = ordered_json::array();
    for (const sim2d::SettingTally& t : tallies.settings)
        settings.push_back({{"rays", t.rays},
                            {"unscattered", t.unscattered},
                            {"lost", t.lost},
                            {"hist", t.hist},
                            {"lobe_hist", t.lobe_hist}});
    ordered_json sections = ordered_json::array();
    for (const auto& radius : tallies.sections) {
        ordered_json row = ordered_json::array();
        for (const auto& st : radius)
            row.push_back(st ? ordered_json::array({st->fibers, st->packing_fraction})
                             : ordered_json());
        sections.push_back(std::move(row));
    }
    return {{"schema", p.theta_bins > 0 ? "loom.sim3d-part/1" : "loom.sim2d-part/1"},
            {"params", params_to_json(p, fibers_label)},
            {"shard", fmt::format("{}/{}", tallies.shard.index, tallies.shard.count)},
            {"complete", tallies.complete},
            {"settings", std::move(settings)},
            {"sections", std::move(sections)}};
}

Sim2dPart read_sim2d_part(const std::filesystem::path& path) {
    const std::string where = path.string();
    const nlohmann::json doc =
        read_json_document(path, {"loom.sim2d-part/1", "loom.sim3d-part/1"});
    Sim2dPart part;
    part.params_json = field<nlohmann::json>(doc, "params", where);
    const nlohmann::json& j = part.params_json;
    const std::string at = where + ": params";
    sim2d::Sim2dParams& p = part.params;
    part.fibers_label = field<std::string>(j, "fibers", at);
    p.thread_radius = field<double>(j, "thread_radius", at);
    p.fiber_radii = field<std::vector<double>>(j, "fiber_radii", at);
    p.gap = field<double>(j, "gap", at);
    p.attempts = field<int>(j, "attempts", at);
    p.configs = field<int>(j, "configs", at);
    p.rays = field<long long>(j, "rays", at);
    p.eta = field<double>(j, "eta", at);
    p.sigma_a = field<std::vector<double>>(j, "sigma_a", at);
    p.theta_i_deg = field<std::vector<double>>(j, "theta_i_deg", at);
    p.bins = field<int>(j, "bins", at);
    p.seed = field<std::uint64_t>(j, "seed", at);
    p.include_unscattered = field<bool>(j, "include_unscattered", at);
    p.max_interactions = field<int>(j, "max_interactions", at);
    p.theta_bins = optional_field(j, "theta_bins", 0, at);
    p.roughness = optional_field(j, "roughness", 0.0, at);
    require((doc["schema"] == "loom.sim3d-part/1") == (p.theta_bins > 0),
            "a sim3d part needs theta_bins >= 1 and a sim2d part none", at);
    p.fibers = part.fibers_label == "single"   ? sim2d::FiberSource::Single
               : part.fibers_label == "random" ? sim2d::FiberSource::Random
                                               : sim2d::FiberSource::Given;
    try {
        // A circles file's section is not in the part: the rest is checked as for one
        // circle of its boundary radius.
        sim2d::Sim2dParams check = p;
        if (p.fibers == sim2d::FiberSource::Given)
            check.fibers = sim2d::FiberSource::Single;
        check.validate();
    } catch (const Error& e) {
        throw Error(e.message(), at);
    }
    if (p.fibers == sim2d::FiberSource::Given) p.given.boundary_radius = p.thread_radius;

    try {
        part.tallies.shard = sim2d::Shard::parse(field<std::string>(doc, "shard", where));
    } catch (const Error& e) {
        throw Error(e.message(), where);
    }
    part.tallies.complete = field<bool>(doc, "complete", where);

    const std::size_t n_radii =
        p.fibers == sim2d::FiberSource::Random ? p.fiber_radii.size() : 1;
    const nlohmann::json& settings = member(doc, "settings", where);
    require(settings.is_array() && settings.size() <= n_radii * p.theta_i_deg.size(),
            fmt::format("'settings' must be an array of at most {} settings",
                        n_radii * p.theta_i_deg.size()),
            where);
    const std::size_t n_sigma = p.sigma_a.size();
    const std::size_t bins = std::size_t(p.bins) * std::size_t(std::max(1, p.theta_bins));
    const bool lobes = p.fibers == sim2d::FiberSource::Single && p.theta_bins == 0;
    for (std::size_t i = 0; i < settings.size(); ++i) {
        const std::string s_at = fmt::format("{}: settings[{}]", where, i);
        sim2d::SettingTally t;
        t.rays = count(settings[i], "rays", s_at);
        t.unscattered = count(settings[i], "unscattered", s_at);
        t.lost = counts(settings[i], "lost", n_sigma, s_at);
        t.hist = counts(settings[i], "hist", n_sigma * bins, s_at);
        t.lobe_hist =
            counts(settings[i], "lobe_hist",
                   lobes ? n_sigma * sim2d::Sim2dTallies::lobes * bins : 0, s_at);
        check_sums(t, bins, lobes,
                   std::uint64_t(p.effective_configs()) * std::uint64_t(p.rays), s_at);
        part.tallies.settings.push_back(std::move(t));
    }
    const nlohmann::json& sections = member(doc, "sections", where);
    require(sections.is_array() && sections.size() <= n_radii,
            fmt::format("'sections' must be an array of at most {} fiber radii", n_radii),
            where);
    const std::size_t configs = std::size_t(p.effective_configs());
    for (std::size_t ri = 0; ri < sections.size(); ++ri) {
        const std::string r_at = fmt::format("{}: sections[{}]", where, ri);
        require(sections[ri].is_array() && sections[ri].size() == configs,
                fmt::format("must be an array of {} packings", configs), r_at);
        auto& row = part.tallies.sections.emplace_back();
        for (const nlohmann::json& st : sections[ri]) {
            if (st.is_null()) {
                row.emplace_back();
                continue;
            }
            require(st.is_array() && st.size() == 2 && st[0].is_number_unsigned()
                        && st[0].get<std::uint64_t>() <= 100'000'000 && st[1].is_number()
                        && st[1].get<double>() >= 0 && st[1].get<double>() <= 1,
                    "a packing must be null or [fibers, packing fraction in [0, 1]]",
                    r_at);
            row.push_back(sim2d::SectionStats{st[0].get<int>(), st[1].get<double>()});
        }
    }
    return part;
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

    const nlohmann::json& results = member(doc, "results", where);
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
