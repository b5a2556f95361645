#include <cmath>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/yarn/patch.h>

namespace loom::yarn {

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

    // Thread i of the patch is draft thread i mod n: positions are cumulative spacings.
    auto end = [&](int i) { return i % draft.ends; };
    auto pick = [&](int j) { return j % draft.picks; };
    std::vector<double> x(ends + 1, 0.0), y(picks + 1, 0.0);
    for (int i = 0; i < ends; ++i) x[i + 1] = x[i] + draft.warp_spacing[end(i)];
    for (int j = 0; j < picks; ++j) y[j + 1] = y[j] + draft.weft_spacing[pick(j)];
    for (int i = 0; i <= ends; ++i) x[i] -= 0.5 * draft.warp_spacing[0];
    for (int j = 0; j <= picks; ++j) y[j] -= 0.5 * draft.weft_spacing[0];

    Patch p;
    p.lattice_a = Eigen::Vector3d(x[ends] - x[0], 0, 0);
    p.lattice_b = Eigen::Vector3d(0, y[picks] - y[0], 0);
    const int m = layout.nodes_per_crossing;
    // Height of yarn `over` at the crossing of end i and pick j.
    auto height = [&](int i, int j, bool warp) {
        double r =
            0.5 * (draft.warp_thickness[end(i)] + draft.weft_thickness[pick(j)]) / 2;
        bool up = draft.over(end(i), pick(j)) == warp;
        return (up ? 1.0 : -1.0) * layout.crimp * r;
    };
    // A smooth (cosine-blended) path through the crossing heights.
    auto blend = [](double a, double b, double s) {
        double w = 0.5 - 0.5 * std::cos(Pi * s);
        return a * (1 - w) + b * w;
    };
    for (int i = 0; i < ends; ++i) {
        PatchYarn yarn;
        yarn.warp = true;
        yarn.thread = end(i);
        yarn.color = draft.warp_colors[end(i)];
        yarn.radius = 0.5 * draft.warp_thickness[end(i)];
        yarn.period = p.lattice_b;
        for (int j = 0; j < picks; ++j)
            for (int q = 0; q < m; ++q) {
                double s = double(q) / m;
                double yy = y[j] + 0.5 * draft.weft_spacing[pick(j)]
                            + s * 0.5
                                  * (draft.weft_spacing[pick(j)]
                                     + draft.weft_spacing[pick(j + 1)]);
                double z = blend(height(i, j, true), height(i, (j + 1) % picks, true), s);
                yarn.points.emplace_back(x[i] + 0.5 * draft.warp_spacing[end(i)], yy, z);
            }
        p.yarns.push_back(std::move(yarn));
    }
    for (int j = 0; j < picks; ++j) {
        PatchYarn yarn;
        yarn.warp = false;
        yarn.thread = pick(j);
        yarn.color = draft.weft_colors[pick(j)];
        yarn.radius = 0.5 * draft.weft_thickness[pick(j)];
        yarn.period = p.lattice_a;
        for (int i = 0; i < ends; ++i)
            for (int q = 0; q < m; ++q) {
                double s = double(q) / m;
                double xx =
                    x[i] + 0.5 * draft.warp_spacing[end(i)]
                    + s * 0.5
                          * (draft.warp_spacing[end(i)] + draft.warp_spacing[end(i + 1)]);
                double z =
                    blend(height(i, j, false), height((i + 1) % ends, j, false), s);
                yarn.points.emplace_back(xx, y[j] + 0.5 * draft.weft_spacing[pick(j)], z);
            }
        p.yarns.push_back(std::move(yarn));
    }
    return p;
}

}  // namespace loom::yarn
