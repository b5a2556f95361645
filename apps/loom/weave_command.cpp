// loom weave: a relaxed, periodic patch of woven yarns with plies, from a weave draft
// (supplement sec. 3).

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <loom/core/atomic_file.h>
#include <loom/core/error.h>
#include <loom/core/interrupt.h>
#include <loom/core/timer.h>
#include <loom/io/formats/patch_export.h>
#include <loom/io/formats/wif_file.h>
#include <loom/io/schemas/patch_json.h>
#include <loom/yarn/cover.h>
#include <loom/yarn/weave.h>

#include "arguments.h"
#include "commands.h"
#include "json_output.h"
#include "plotting.h"

namespace loom::app {

namespace {

struct WeaveArgs {
    std::string pattern, out, curves, obj, plot, solver = "gauss-newton", density;
    yarn::PatchLayout layout;
    yarn::RelaxParams relax;
    yarn::PlyLayout plies;
    double thickness = 0;
    bool no_relax = false;
};

yarn::WeaveDraft load_draft(const std::string& pattern) {
    std::error_code ec;  // a name no file can have is a pattern name, or an error there
    if (std::filesystem::path(pattern).extension() == ".wif"
        || std::filesystem::exists(pattern, ec)) {
        io::WifDocument doc = io::read_wif_file(pattern);
        for (const std::string& w : doc.warnings) spdlog::warn("{}", w);
        return doc.draft;
    }
    return yarn::builtin_draft(pattern);
}

void run(WeaveArgs& a) {
    for (const std::string& file : {a.out, a.curves, a.obj})
        if (!file.empty()) check_output_file(file);
    if (!a.plot.empty()) check_plot_file(a.plot);
    a.relax.solver = a.solver == "lbfgs" ? yarn::RelaxParams::Solver::Lbfgs
                                         : yarn::RelaxParams::Solver::GaussNewton;
    a.relax.validate();
    a.plies.validate();
    const yarn::WeaveDraft full = load_draft(a.pattern);
    const yarn::Density asked =
        a.density.empty() ? yarn::Density{} : parse_density(a.density);
    const yarn::Weave woven = [&] {
        InterruptGuard interrupt;
        // A long relaxation says where it is every two seconds.
        const Timer timer;
        double last = 0;
        const auto progress = [&](const yarn::RelaxStep& step) {
            if (timer.seconds() - last < 2) return;
            last = timer.seconds();
            spdlog::info(
                "relax: iteration {}, energy {:.6g}, largest force {:.3g} ({:.0f} s)",
                step.iteration, step.energy, step.residual, last);
        };
        return yarn::weave(full, {.layout = a.layout,
                                  .density = asked,
                                  .thickness = a.thickness,
                                  .relax = a.relax,
                                  .plies = a.plies,
                                  .relax_patch = !a.no_relax,
                                  .stop = &interrupt.flag(),
                                  .progress = progress});
    }();
    const yarn::Repeat& repeat = woven.repeat;
    const yarn::WeaveDraft& draft = woven.draft;
    const yarn::Patch& patch = woven.patch;
    const yarn::RelaxReport& report = woven.relax;
    spdlog::info("{}: {} ends x {} picks, minimal repeat {} x {}{}", full.name, full.ends,
                 full.picks, repeat.ends, repeat.picks,
                 repeat.whole ? "" : " (the draft is not a whole number of repeats)");
    // Flattened yarns interlace down to a tenth of round (section_room); where they would
    // have to be flatter, the relaxed cloth comes out thicker than the draft says.
    const yarn::PatchYarn& warp = patch.yarns.front();
    const yarn::PatchYarn& weft = patch.yarns.back();
    spdlog::info(
        "yarn sections (half-width x half-height): warp {:.3g} x {:.3g} mm, weft "
        "{:.3g} x {:.3g} mm",
        warp.half_width, warp.half_height, weft.half_width, weft.half_height);
    const yarn::SectionRoom room = yarn::section_room(draft);
    double flattest = 1;
    bool too_thick = false;
    for (const yarn::PatchYarn& y : patch.yarns) {
        flattest = std::min(flattest, y.half_height / y.half_width);
        too_thick = too_thick || y.half_height > (y.warp ? room.warp : room.weft) * 1.001;
    }
    if (too_thick)
        spdlog::warn(
            "the threads are too thick for their spacing to interlace at "
            "height {:.2f} x width: the relaxed cloth will be thicker than the "
            "draft's{}",
            flattest,
            a.layout.flatness > 0 ? " (the default --flatness 0 flattens them to fit)"
                                  : "");
    spdlog::debug("drawdown (top pick first):\n{}", yarn::drawdown_text(draft));
    if (!a.no_relax)
        spdlog::info(
            "relaxed in {:.2f} s: energy {:.6g} -> {:.6g}, largest force {:.3g}, "
            "{} iterations{}",
            woven.relax_seconds, report.initial_energy, report.energy, report.residual,
            report.iterations, report.converged ? "" : " (not converged)");
    if (!woven.complete)
        spdlog::warn("interrupted: writing the patch as relaxed so far (not converged)");
    const yarn::Density density = yarn::density(draft);
    // Cover: what a viewer sees of the cloth from above (1: closed, no light through),
    // on a grid of 64 points per thread spacing, at most 4 million (and 1 to 10^4 per
    // mm).
    const double cover = yarn::cover_factor(
        patch,
        std::clamp(std::min(6.4 * std::min(density.ends, density.picks),
                            std::sqrt(4e6 / (patch.lattice_a.x() * patch.lattice_b.y()))),
                   1.0, 1e4));
    spdlog::info("{:g} ends x {:g} picks per cm; cover factor {:.3f}", density.ends,
                 density.picks, cover);
    const double clearance = yarn::min_clearance(patch);
    if (clearance < 0.99)
        spdlog::warn("yarn centerlines come within {:.3f} of their half-width sums",
                     clearance);

    const std::vector<yarn::PliedYarn>& plies = woven.plies;
    double worst = 0;
    for (const yarn::PliedYarn& y : plies)
        for (const yarn::BsplineFit& f : y.plies) worst = std::max(worst, f.max_error);
    // A cusp folds a ply back on itself (patch_plies.h: sharpest_ply_turn); a smooth
    // helix turns about 4 to 11 degrees per chord, a cusp 30 or more.
    const double sharpest_turn = yarn::sharpest_ply_turn(plies) * 180 / Pi;
    spdlog::info(
        "{} yarns, {} plies each; B-spline fit error up to {:.3g} mm, sharpest "
        "ply turn {:.1f} deg per chord",
        plies.size(), a.plies.count, worst, sharpest_turn);
    if (sharpest_turn > 30)
        spdlog::warn(
            "a ply turns {:.0f} degrees in one chord: a cusp where its yarn kinks",
            sharpest_turn);

    nlohmann::ordered_json params = {
        {"pattern", a.pattern},
        {"name", draft.name},
        {"repeat", {repeat.ends, repeat.picks}},
        {"ends", a.layout.ends > 0 ? a.layout.ends : draft.ends},
        {"picks", a.layout.picks > 0 ? a.layout.picks : draft.picks},
        {"density_per_cm", {density.ends, density.picks}},
        {"thickness", a.thickness},
        {"cover_factor", cover},
        {"nodes_per_crossing", a.layout.nodes_per_crossing},
        {"crimp", a.layout.crimp},
        {"flatness", a.layout.flatness},
        {"stretch", a.relax.stretch},
        {"bend", a.relax.bend},
        {"contact", a.relax.contact},
        {"contraction", a.relax.contraction},
        {"plane", a.relax.plane},
        {"solver", a.solver},
        {"relaxed", !a.no_relax},
        {"min_clearance", clearance},
        {"ply_sharpest_turn_deg", sharpest_turn},
        {"plies", a.plies.count},
        {"ply_pitch", a.plies.pitch},
    };
    std::string text = io::patch_to_json(patch, plies, report, params).dump() + "\n";
    JsonOutput json(text, a.out, !a.plot.empty(), "weave");
    if (!a.curves.empty()) write_file_atomic(a.curves, io::mitsuba_curves(plies));
    if (!a.obj.empty()) write_file_atomic(a.obj, io::tube_obj(patch));
    if (!a.plot.empty())
        run_plot_script(
            "patch.py",
            fmt::format("views {} {}", shell_quote(a.plot), shell_quote(json.path())),
            a.plot);
    if (!woven.complete) throw Interrupted{};
}

}  // namespace

void add_weave_command(CLI::App& app) {
    auto a = std::make_shared<WeaveArgs>();
    CLI::App* cmd = app.add_subcommand(
        "weave",
        "A relaxed periodic patch of woven yarns with plies, from a weave draft");
    cmd->add_option("--pattern", a->pattern,
                    "plain, basket[:N], twill:U/D[:z|s], satin:N[:MOVE], or a .wif file")
        ->required();
    cmd->add_option("--density", a->density,
                    "Threads per cm, N or ENDS,PICKS (default: the draft's spacing; the "
                    "built-ins' is 10)");
    cmd->add_option("--thickness", a->thickness,
                    "Every thread this many times as thick as its spacing, in [0.05, "
                    "1.5] (default: the draft's; the built-ins' 0.5; near 1 closes the "
                    "cloth)")
        ->check(finite_number());
    cmd->add_option("--ends", a->layout.ends,
                    "Warp yarns in the patch, a multiple of the repeat's (default: the "
                    "repeat)")
        ->check(integer_in(1, 512));
    cmd->add_option("--picks", a->layout.picks,
                    "Weft yarns in the patch, a multiple of the repeat's (default: the "
                    "repeat)")
        ->check(integer_in(1, 512));
    cmd->add_option("--nodes-per-crossing", a->layout.nodes_per_crossing,
                    "Centerline nodes between two crossings")
        ->check(integer_in(1, k_int_max))
        ->capture_default_str();
    cmd->add_option("--crimp", a->layout.crimp,
                    "Initial crossing height, in half the two yarns' half-height sum")
        ->check(finite_number())
        ->capture_default_str();
    cmd->add_option("--flatness", a->layout.flatness,
                    "Yarn height / width, in [0.1, 1] (1: round yarns; 0: as round as "
                    "the draft leaves room for)")
        ->check(finite_number())
        ->capture_default_str();
    cmd->add_option("--stretch", a->relax.stretch, "Stretching stiffness k_s")
        ->check(finite_number())
        ->capture_default_str();
    cmd->add_option("--bend", a->relax.bend, "Bending stiffness k_b (mm^2 k_s)")
        ->check(finite_number())
        ->capture_default_str();
    cmd->add_option("--contact", a->relax.contact, "Contact stiffness k_c (k_s / mm^2)")
        ->check(finite_number())
        ->capture_default_str();
    cmd->add_option("--contraction", a->relax.contraction,
                    "Rest length over initial length: the weaving tension")
        ->check(finite_number())
        ->capture_default_str();
    cmd->add_option("--solver", a->solver,
                    "gauss-newton (second order) or lbfgs (first order)")
        ->check(CLI::IsMember({"gauss-newton", "lbfgs"}))
        ->capture_default_str();
    cmd->add_option("--iterations", a->relax.max_iterations, "Most solver iterations")
        ->check(integer_in(1, k_int_max))
        ->capture_default_str();
    cmd->add_flag("--no-relax", a->no_relax, "Keep the initial parametric yarns");
    cmd->add_option("--plies", a->plies.count, "Twisted plies per yarn")
        ->check(integer_in(1, k_int_max))
        ->capture_default_str();
    cmd->add_option("--ply-pitch", a->plies.pitch,
                    "Yarn length per ply turn, mm (0: 8 yarn radii; negative: S twist)")
        ->check(finite_number())
        ->capture_default_str();
    cmd->add_option("--out", a->out,
                    "Write the loom.patch/1 JSON here (default: stdout)");
    cmd->add_option("--curves", a->curves,
                    "Also write the plies as a Mitsuba 3 bsplinecurve file");
    cmd->add_option("--obj", a->obj, "Also write a tube-mesh preview (OBJ)");
    cmd->add_option("--plot", a->plot, "Also draw top and side views into this PNG");
    cmd->callback([a] { run(*a); });
}

}  // namespace loom::app
