#pragma once

// What fuzz_sim2d and fuzz_sim3d share: a loom.sim2d/1 or loom.sim3d/1 file read as
// `loom fit` reads its target, then a few iterations of the fit on it.

#include <filesystem>
#include <map>
#include <utility>
#include <vector>

#include <loom/fit/fitter.h>
#include <loom/io/schemas/sim2d_json.h>

namespace loom::fuzz {

/// \brief io::read_sim2d_file, the results grouped by (fiber radius, sigma_a) as `loom
/// fit` groups them, and the first group fitted per angle and jointly with a tiny
/// budget (4 offsets, 1 restart, 2 Adam iterations): enough to run check_target and the
/// model on every bin of the target, not to converge.
inline void read_and_fit(const std::filesystem::path& path) {
    const io::Sim2dFile file = io::read_sim2d_file(path);
    std::vector<fit::TargetGroup> groups;
    std::map<std::pair<double, double>, std::size_t> index;
    for (const sim2d::Sim2dResult& r : file.results) {
        auto [it, added] =
            index.try_emplace({r.fiber_radius.value_or(-1), r.sigma_a}, groups.size());
        if (added) {
            groups.emplace_back();
            groups.back().fiber_radius = r.fiber_radius;
            groups.back().sigma_a = r.sigma_a;
            groups.back().sigma_a_guess = r.sigma_a * file.thread_radius;
        }
        groups[it->second].angles.push_back(
            {r.theta_i_deg, r.intensity, file.theta_bins});
    }
    if (groups.empty()) return;
    groups.resize(1);
    fit::FitOptions options;
    options.eta = file.eta;
    options.heights = 4;
    options.restarts = 1;
    options.adam.max_iterations = 2;
    for (bool joint : {false, true}) {
        options.joint = joint;
        (void)fit::fit_groups(groups, options);
    }
}

}  // namespace loom::fuzz
