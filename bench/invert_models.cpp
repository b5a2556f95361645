// The validation of issue 19: photos of known fibers and threads path-traced in the
// validation views (inverse/synthetic.h: front-, top-, bottom- and side-lit, backlit,
// and two held-out views), inverted, and compared with the truth and with the renders'
// own noise:
//
//   build/bench/invert_models [--size N] [--spp S] [--compare D] [--case NAME]
//                             [--group a|b|c] [--json FILE]
//
// The cases: (a) single Chiang fibers (inverse::single_fiber()), light, mid and dark
// absorption x cuticle tilt 0, 2 and 4 degrees; (b) 2-ply threads of Chiang fibers
// (inverse::synthetic_thread()); (c) 2-ply threads of the thread BCSDF
// (invert_roundtrip's sets). Each is trained on the 4 photos without the backlit one
// (`-4v`) and on the 5 with it (`-5v`); the views not trained on are held out. Photos are
// rendered at --size (default 128) pixels square and --spp (default 64) samples per pixel
// from seed A, and again from seed B with the true material: each view's noise floor is
// the relative RMS between the two (synthetic.h's photo_differences: over the pixels that
// see the thread, both images box-filtered by --compare, default 4, which averages 64
// samples' per-pixel noise down to a few percent). A prediction's error is the relative
// RMS between the photo (seed A) and the inverted material's render (seed B), likewise; a
// held-out view passes within max(1.5 floor, floor + 2 %). Prints each inversion's
// parameters, errors and time as it goes, then a markdown table; --json writes every
// number.
#include <array>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <optional>
#include <string>
#include <variant>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <loom/core/error.h>
#include <loom/core/timer.h>
#include <loom/inverse/invert.h>
#include <loom/inverse/synthetic.h>

#include "bench_args.h"

namespace {

using namespace loom;
using fiber::ChiangParams;
using fiber::ThreadParams;
using FiberParams = std::variant<ThreadParams<double, 3>, ChiangParams<double, 3>>;

struct Case {
    std::string name;
    char group;  ///< 'a', 'b' or 'c' (the file's comment)
    inverse::StraightThread geometry;
    FiberParams truth;
    bool train_backlit;
};

ChiangParams<double, 3> chiang(std::array<double, 3> sigma_a, double beta_m,
                               double beta_n, double tilt) {
    ChiangParams<double, 3> c;
    c.sigma_a = Spectrum<double, 3>(sigma_a[0], sigma_a[1], sigma_a[2]);
    c.beta_m = beta_m;
    c.beta_n = beta_n;
    c.alpha = tilt;
    return c;
}

ThreadParams<double, 3> thread(std::array<double, 3> sigma_a, std::array<double, 3> alpha,
                               std::array<double, 3> beta, std::array<double, 3> lambda) {
    ThreadParams<double, 3> t;
    t.sigma_a = Spectrum<double, 3>(sigma_a[0], sigma_a[1], sigma_a[2]);
    t.beta_m = alpha;
    t.beta_n = beta;
    t.scale.lambda = lambda;
    return t;
}

/// Every case, in a fixed order (a case's seeds come from its place in it).
std::vector<Case> all_cases() {
    struct Absorption {
        const char* name;
        std::array<double, 3> sigma_a;
        double beta_m, beta_n;
    };
    const Absorption fibers[] = {{"light", {0.2, 0.3, 0.5}, 0.25, 0.3},
                                 {"mid", {0.6, 1.0, 1.6}, 0.3, 0.3},
                                 {"dark", {1.5, 2.2, 3.0}, 0.35, 0.25}};
    const std::pair<const char*, ThreadParams<double, 3>> threads[] = {
        {"sim3d-dyed", thread({0.15, 0.6, 1.4}, {0.375, 0.165, 0.239},
                              {0.994, 0.804, 0.307}, {0.286, 0.279, 0.067})},
        {"dark-glossy",
         thread({1.5, 1.0, 0.5}, {0.15, 0.1, 0.2}, {0.5, 0.6, 0.3}, {0.35, 0.25, 0.1})},
        {"bright-matte",
         thread({0.05, 0.1, 0.3}, {0.5, 0.4, 0.45}, {0.9, 0.9, 0.6}, {0.2, 0.55, 0.1})}};
    std::vector<Case> cases;
    for (const bool backlit : {false, true}) {
        const std::string views = backlit ? "-5v" : "-4v";
        for (const Absorption& f : fibers)
            for (const double tilt : {0.0, 2.0, 4.0})
                cases.push_back({fmt::format("fiber-{}-tilt{:g}{}", f.name, tilt, views),
                                 'a', inverse::single_fiber(),
                                 chiang(f.sigma_a, f.beta_m, f.beta_n, tilt), backlit});
        cases.push_back({"plied-mid-tilt2" + views, 'b', inverse::synthetic_thread(),
                         chiang(fibers[1].sigma_a, 0.3, 0.3, 2), backlit});
        for (const auto& [name, params] : threads)
            cases.push_back({std::string("thread-") + name + views, 'c',
                             inverse::synthetic_thread(), params, backlit});
    }
    return cases;
}

render::Material material_of(const FiberParams& p) {
    return std::visit(
        [](const auto& params) {
            return render::Material(render::FiberMaterial{fiber::make_bcsdf(params)});
        },
        p);
}

/// The model's name in loom.thread/1 ("thread" or "chiang").
std::string model_name(const FiberParams& p) {
    return std::holds_alternative<ThreadParams<double, 3>>(p) ? "thread" : "chiang";
}

/// The free parameters of \p p by name, in their order.
nlohmann::ordered_json named_values(const FiberParams& p) {
    nlohmann::ordered_json out;
    std::visit(
        [&](auto params) {
            fiber::for_each_free_param(params, [&](const fiber::ParamInfo& info,
                                                   double v) { out[info.name] = v; });
        },
        p);
    return out;
}

/// \brief How far \p got is from \p truth when both are of one model, in the units of
/// the criteria: sigma_a relative, every other parameter absolute (tilts in
/// degrees); by name. Empty for different models.
nlohmann::ordered_json parameter_errors(const FiberParams& truth,
                                        const FiberParams& got) {
    nlohmann::ordered_json out;
    if (truth.index() != got.index()) return out;
    const nlohmann::ordered_json t = named_values(truth), g = named_values(got);
    for (const auto& [name, value] : t.items()) {
        const double want = value.get<double>(), have = g[name].get<double>();
        out[name] = name.starts_with("sigma_a") ? std::abs(have - want) / want
                                                : std::abs(have - want);
    }
    return out;
}

/// \brief The table's summary of parameter_errors(): the worst sigma_a (%), then each
/// other parameter's error, or only the worst if there are more than four.
std::string error_summary(const nlohmann::ordered_json& errors) {
    if (errors.empty()) return "—";
    double sigma = 0, worst = -1;
    std::string others, worst_text;
    int count = 0;
    for (const auto& [name, e] : errors.items()) {
        const double v = e.get<double>();
        if (name.starts_with("sigma_a")) {
            sigma = std::max(sigma, v);
            continue;
        }
        const std::string item = fmt::format(", {} {:.3g}", name, v);
        others += item;
        ++count;
        if (v > worst) worst = v, worst_text = item;
    }
    return fmt::format("σa ≤ {:.1f} %{}", 100 * sigma, count > 4 ? worst_text : others);
}

std::string sigma_a_text(const FiberParams& p) {
    return std::visit(
        [](const auto& params) {
            return fmt::format("({:.2f}, {:.2f}, {:.2f})", params.sigma_a[0],
                               params.sigma_a[1], params.sigma_a[2]);
        },
        p);
}

/// The process's CPU time in seconds, all threads together.
double cpu_seconds() {
    return double(std::clock()) / CLOCKS_PER_SEC;
}

/// One inversion of a case's training photos.
struct Inversion {
    std::string model;
    FiberParams params;
    double loss = 0, seconds = 0, cpu_seconds = 0;
    std::string failure;  ///< the Error's message if it threw
};

/// The inversions of one case: the thread model (the one the inversion has).
std::vector<Inversion> invert_all(const inverse::Capture& training,
                                  const inverse::InvertOptions& options) {
    Inversion inv;
    inv.model = "thread";
    Timer timer;
    const double cpu = cpu_seconds();
    try {
        const inverse::InvertResult r = inverse::invert(training, options);
        inv.params = r.params;
        inv.loss = r.loss;
    } catch (const Error& e) {
        inv.failure = e.message();
    }
    inv.seconds = timer.seconds();
    inv.cpu_seconds = cpu_seconds() - cpu;
    return {inv};
}

bool passes(double error, double floor) {
    return error <= std::max(1.5 * floor, floor + 0.02);
}

struct Settings {
    int size = 128, spp = 64, compare = 4;
    std::string stages = "quick";
};

/// A case's photos (seed A) and each view's noise floor (against seed B).
struct CasePhotos {
    inverse::ValidationCapture photos;
    std::vector<double> floor_training, floor_heldout;
    std::uint64_t seed_b = 0;
};

/// The photos of case \p c, the \p index-th of all_cases() (its seeds).
CasePhotos photograph(const Case& c, std::size_t index, const Settings& s) {
    // Photos from seed A, the true material's second render and the predictions from
    // seed B; training and held-out photos from streams apart.
    const std::uint64_t seed_a = 1000 * index;
    CasePhotos p{inverse::validation_capture(c.geometry, s.size, c.train_backlit),
                 {},
                 {},
                 seed_a + 500};
    const render::Material truth = material_of(c.truth);
    inverse::ValidationCapture reference = p.photos;
    inverse::render_photos(p.photos.training, truth, s.spp, seed_a);
    inverse::render_photos(p.photos.heldout, truth, s.spp, seed_a + 100);
    inverse::render_photos(reference.training, truth, s.spp, p.seed_b);
    inverse::render_photos(reference.heldout, truth, s.spp, p.seed_b + 100);
    p.floor_training =
        inverse::photo_differences(p.photos.training, reference.training, s.compare);
    p.floor_heldout =
        inverse::photo_differences(p.photos.heldout, reference.heldout, s.compare);
    return p;
}

/// \brief The prediction of \p inv against the photos of case \p c: prints it, appends
/// its row to \p table and returns its JSON record.
nlohmann::ordered_json evaluate(const Case& c, const CasePhotos& p, const Inversion& inv,
                                const Settings& s, std::string& table) {
    nlohmann::ordered_json record = {{"case", c.name},
                                     {"group", std::string(1, c.group)},
                                     {"train_backlit", c.train_backlit},
                                     {"truth_model", model_name(c.truth)},
                                     {"truth", named_values(c.truth)},
                                     {"model", inv.model},
                                     {"seconds", inv.seconds},
                                     {"cpu_seconds", inv.cpu_seconds},
                                     {"stages", s.stages},
                                     {"photo_size", s.size},
                                     {"photo_spp", s.spp},
                                     {"compare_downsample", s.compare}};
    std::optional<render::Material> predicted;
    std::string failure = inv.failure;
    if (failure.empty()) try {
            predicted = material_of(inv.params);
        } catch (const Error& e) {
            failure = "the inverted parameters are refused: " + e.message();
        }
    if (!failure.empty()) {
        std::printf("  %s model: failed after %.1f s: %s\n", inv.model.c_str(),
                    inv.seconds, failure.c_str());
        table +=
            fmt::format("| {} | {} | {} | failed: {} | | | | no | {:.0f} s |\n", c.name,
                        inv.model, sigma_a_text(c.truth), failure, inv.seconds);
        record["failure"] = failure;
        record["heldout_pass"] = false;
        return record;
    }
    inverse::ValidationCapture renders = p.photos;
    inverse::render_photos(renders.training, *predicted, s.spp, p.seed_b);
    inverse::render_photos(renders.heldout, *predicted, s.spp, p.seed_b + 100);
    const std::vector<double> error_training = inverse::photo_differences(
                                  p.photos.training, renders.training, s.compare),
                              error_heldout = inverse::photo_differences(
                                  p.photos.heldout, renders.heldout, s.compare);
    nlohmann::ordered_json views;
    std::string held_text, train_text, held_cells;
    bool all_pass = true;
    for (std::size_t i = 0; i < p.photos.heldout.photos.size(); ++i) {
        const std::string& name = p.photos.heldout.photos[i].name;
        const bool ok = passes(error_heldout[i], p.floor_heldout[i]);
        all_pass = all_pass && ok;
        views[name] = {{"trained", false},
                       {"error", error_heldout[i]},
                       {"floor", p.floor_heldout[i]},
                       {"pass", ok}};
        held_text += fmt::format(" {} {:.2f}% (floor {:.2f}%)", name,
                                 100 * error_heldout[i], 100 * p.floor_heldout[i]);
        held_cells += fmt::format("{} {:.1f}/{:.1f}{} ", name, 100 * error_heldout[i],
                                  100 * p.floor_heldout[i], ok ? "" : " ✗");
    }
    double train_hi = 0, train_floor = 0;
    for (std::size_t i = 0; i < p.photos.training.photos.size(); ++i) {
        const std::string& name = p.photos.training.photos[i].name;
        views[name] = {{"trained", true},
                       {"error", error_training[i]},
                       {"floor", p.floor_training[i]}};
        train_text += fmt::format(" {} {:.2f}% (floor {:.2f}%)", name,
                                  100 * error_training[i], 100 * p.floor_training[i]);
        train_hi = std::max(train_hi, error_training[i]);
        train_floor = std::max(train_floor, p.floor_training[i]);
    }
    const nlohmann::ordered_json errors = parameter_errors(c.truth, inv.params),
                                 recovered = named_values(inv.params);
    std::string params_text;
    for (const auto& [name, v] : recovered.items())
        params_text += fmt::format(" {} {:.4g}", name, v.get<double>());
    std::printf(
        "  %s model: inverted in %.1f s (%.0f s CPU), loss %.4g\n    held out:%s\n    "
        "training:%s\n    parameters:%s\n    against the truth: %s\n",
        inv.model.c_str(), inv.seconds, inv.cpu_seconds, inv.loss, held_text.c_str(),
        train_text.c_str(), params_text.c_str(), error_summary(errors).c_str());
    table += fmt::format(
        "| {} | {} | {} | {} | {}| {:.1f} % ({:.1f} %) | {} | {} | {:.0f} "
        "s |\n",
        c.name, inv.model, sigma_a_text(c.truth), sigma_a_text(inv.params), held_cells,
        100 * train_hi, 100 * train_floor, error_summary(errors), all_pass ? "yes" : "no",
        inv.seconds);
    record["params"] = recovered;
    record["parameter_error"] = errors;
    record["loss"] = inv.loss;
    record["views"] = views;
    record["heldout_pass"] = all_pass;
    return record;
}

}  // namespace

int main(int argc, char** argv) {
    Settings settings;
    std::string json_path, only, group;
    const auto integer = [](int& v) {
        return [&v](const std::string& s) { v = bench::to_int(s); };
    };
    const auto text = [](std::string& v) {
        return [&v](const std::string& s) { v = s; };
    };
    const char* usage =
        "usage: invert_models [--size N] [--spp S] [--compare D] [--stages "
        "quick|default]\n"
        "                     [--case NAME] [--group a|b|c] [--json FILE]\n"
        "Inversions of known fibers and threads against the truth and the renders' noise "
        "floor (bench/invert_models.cpp).\n";
    bench::parse_flags(argc, argv, usage,
                       {{"--size", integer(settings.size)},
                        {"--spp", integer(settings.spp)},
                        {"--compare", integer(settings.compare)},
                        {"--stages", text(settings.stages)},
                        {"--case", text(only)},
                        {"--group", text(group)},
                        {"--json", text(json_path)}});
    const std::vector<Case> cases = all_cases();
    bool known = only.empty();
    for (const Case& c : cases) known = known || c.name == only;
    if (!known || !(group.empty() || group == "a" || group == "b" || group == "c")
        || !(settings.stages == "quick" || settings.stages == "default")) {
        std::fprintf(stderr,
                     "invert_models: error: no case '%s' in group '%s', or stages '%s' "
                     "neither quick nor default\n%s",
                     only.c_str(), group.c_str(), settings.stages.c_str(), usage);
        return 2;
    }
    inverse::InvertOptions options;
    // quick: a quarter of the default stages' work (InvertOptions), for the many cases.
    if (settings.stages == "quick") options.stages = {{32, 32, 100}, {64, 32, 40, 8}};
    nlohmann::ordered_json report = nlohmann::json::array();
    std::string table;
    Timer total;
    for (std::size_t k = 0; k < cases.size(); ++k) {
        const Case& c = cases[k];
        if ((!only.empty() && c.name != only) || (!group.empty() && group[0] != c.group))
            continue;
        Timer render_timer;
        const CasePhotos photos = photograph(c, k, settings);
        std::printf("%s: %s truth, sigma_a %s, photos rendered in %.1f s\n",
                    c.name.c_str(), model_name(c.truth).c_str(),
                    sigma_a_text(c.truth).c_str(), render_timer.seconds());
        std::fflush(stdout);
        options.seed = 1000 * k + 7;
        for (const Inversion& inv : invert_all(photos.photos.training, options)) {
            report.push_back(evaluate(c, photos, inv, settings, table));
            std::fflush(stdout);
        }
    }
    std::printf(
        "\n| case | model | true σa | inverted σa | held out: error / floor (%%) | "
        "training: worst (floor) | parameters off by | held out pass | inversion "
        "|\n|---|---|---|---|---|---|---|---|---|\n%s\ntotal %.0f s\n",
        table.c_str(), total.seconds());
    if (!json_path.empty()) std::ofstream(json_path) << report.dump(2) << "\n";
    return 0;
}
