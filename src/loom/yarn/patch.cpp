#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/yarn/patch.h>

namespace loom::yarn {

SectionRoom section_room(const WeaveDraft& draft) {
    draft.validate();
    // Threads i and i + 1 of one family (cyclically: the draft tiles), whose centres lie
    // half their two spacings apart.
    auto room = [](const std::vector<double>& spacing,
                   const std::vector<double>& thickness) {
        double least = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < spacing.size(); ++i) {
            const std::size_t j = (i + 1) % spacing.size();
            const double centres = 0.5 * (spacing[i] + spacing[j]);
            const double half_width = 0.25 * (thickness[i] + thickness[j]);
            least = std::min(least, centres / std::sqrt(3.0) - half_width);
        }
        return least;
    };
    // A warp passes between neighbouring picks, a weft between neighbouring ends.
    return {room(draft.weft_spacing, draft.weft_thickness),
            room(draft.warp_spacing, draft.warp_thickness)};
}

Patch initial_patch(const WeaveDraft& draft, const PatchLayout& layout) {
    draft.validate();
    const int ends = layout.ends > 0 ? layout.ends : draft.ends;
    const int picks = layout.picks > 0 ? layout.picks : draft.picks;
    require(ends >= 1 && ends <= 512 && picks >= 1 && picks <= 512,
            fmt::format("a {} x {} patch: each side must be in [1, 512] threads", ends,
                        picks),
            "weave");
    require(layout.nodes_per_crossing >= 2 && layout.nodes_per_crossing <= 64,
            "nodes per crossing must be in [2, 64]", "weave");
    require(std::isfinite(layout.crimp) && layout.crimp >= 0 && layout.crimp <= 4,
            "crimp must be in [0, 4]", "weave");
    require(
        std::isfinite(layout.flatness)
            && (layout.flatness == 0 || (layout.flatness >= 0.1 && layout.flatness <= 1)),
        "yarn flatness (height / width) must be in [0.1, 1], or 0 to fit the draft",
        "weave");

    // A patch tiles only if it holds whole repeats of the draft in both directions.
    require(
        ends % draft.ends == 0 && picks % draft.picks == 0,
        fmt::format("a {} x {} patch does not tile: each side must be a multiple of the "
                    "draft's {} x {} repeat",
                    ends, picks, draft.ends, draft.picks),
        "weave");

    // Thread i of the patch is draft thread i mod n. centre_x[i] is end i's position
    // (cumulative spacings, end 0 at 0), centre_x[ends] its copy one lattice vector on;
    // likewise centre_y for the picks.
    auto end = [&](int i) { return i % draft.ends; };
    auto pick = [&](int j) { return j % draft.picks; };
    auto centres = [](int n, const std::vector<double>& spacing) {
        std::vector<double> c(std::size_t(n) + 1, 0.0);
        const int k = int(spacing.size());
        for (int i = 0; i < n; ++i)
            c[i + 1] = c[i] + 0.5 * (spacing[i % k] + spacing[(i + 1) % k]);
        return c;
    };
    const std::vector<double> centre_x = centres(ends, draft.warp_spacing);
    const std::vector<double> centre_y = centres(picks, draft.weft_spacing);

    Patch p;
    p.lattice_a = Eigen::Vector3d(centre_x[ends], 0, 0);
    p.lattice_b = Eigen::Vector3d(0, centre_y[picks], 0);
    const int m = layout.nodes_per_crossing;
    const SectionRoom room = section_room(draft);
    auto half_height = [&](bool warp, double half_width) {
        if (layout.flatness > 0) return layout.flatness * half_width;
        return std::clamp(warp ? room.warp : room.weft, 0.1 * half_width, half_width);
    };
    auto warp_half_height = [&](int i) {
        return half_height(true, 0.5 * draft.warp_thickness[end(i)]);
    };
    auto weft_half_height = [&](int j) {
        return half_height(false, 0.5 * draft.weft_thickness[pick(j)]);
    };
    // Height of the warp (or weft) at the crossing of end i and pick j.
    auto height = [&](int i, int j, bool warp) {
        const double r = 0.5 * (warp_half_height(i) + weft_half_height(j));
        bool up = draft.over(end(i), pick(j)) == warp;
        return (up ? 1.0 : -1.0) * layout.crimp * r;
    };
    // One yarn: thread t of its role, crossing the n threads of the other role, whose
    // centres are `along`, at fixed position `at`; a cosine blend between crossing
    // heights.
    auto add_yarn = [&](bool warp, int t, int n, const std::vector<double>& along,
                        double at) {
        PatchYarn yarn;
        yarn.warp = warp;
        yarn.thread = warp ? end(t) : pick(t);
        yarn.color = warp ? draft.warp_colors[end(t)] : draft.weft_colors[pick(t)];
        yarn.half_width =
            0.5 * (warp ? draft.warp_thickness[end(t)] : draft.weft_thickness[pick(t)]);
        yarn.half_height = warp ? warp_half_height(t) : weft_half_height(t);
        yarn.period = warp ? p.lattice_b : p.lattice_a;
        yarn.lane = at;
        for (int c = 0; c < n; ++c) {
            const double h0 = warp ? height(t, c, true) : height(c, t, false);
            const double h1 =
                warp ? height(t, (c + 1) % n, true) : height((c + 1) % n, t, false);
            for (int q = 0; q < m; ++q) {
                const double s = double(q) / m, w = 0.5 - 0.5 * std::cos(Pi * s);
                const double u = along[c] + s * (along[c + 1] - along[c]);
                const double z = h0 * (1 - w) + h1 * w;
                yarn.points.push_back(warp ? Eigen::Vector3d(at, u, z)
                                           : Eigen::Vector3d(u, at, z));
            }
        }
        p.yarns.push_back(std::move(yarn));
    };
    for (int i = 0; i < ends; ++i) add_yarn(true, i, picks, centre_y, centre_x[i]);
    for (int j = 0; j < picks; ++j) add_yarn(false, j, ends, centre_x, centre_y[j]);
    return p;
}

}  // namespace loom::yarn
