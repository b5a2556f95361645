// The validation of issue 19: photos of known fibers and threads path-traced in the
// validation views (inverse/synthetic.h: front-, top-, bottom- and side-lit, backlit,
// and two held-out views), inverted, and compared with the truth and with the renders'
// own noise:
//
//   build/bench/invert_models [--size N] [--spp S] [--compare D] [--stages quick|default]
//                             [--model auto|thread|chiang] [--case NAME] [--group a|b|c]
//                             [--json FILE]
//
// The cases: (a) single Chiang fibers (inverse::single_fiber()), light, mid and dark
// absorption x cuticle tilt 0, 2 and 4 degrees; (b) 2-ply threads of Chiang fibers
// (inverse::synthetic_thread()); (c) 2-ply threads of the thread BCSDF
// (invert_roundtrip's sets). Each is trained on the 4 photos without the backlit one
// (`-4v`) and on the 5 with it (`-5v`); the tilt-4 fibers and a thread-BCSDF thread of
// tilt 3 (the last cases) also by the thread model with its tilt held at 0
// (`thread-no-tilt`); the views not trained on are held out and passed
// to the inversion as its validation photos. Photos are rendered at --size (default 128)
// pixels square and
// --spp (default 64) samples per pixel from seed A, and again from seed B with the true
// material: each view's noise floor is the relative RMS between the two (synthetic.h's
// photo_differences: over the pixels that see the thread, both images box-filtered by
// --compare, default 4, which averages 64 samples' per-pixel noise down to a few
// percent). A prediction's error is the relative RMS between the photo (seed A) and the
// inverted material's render (seed B), likewise; a held-out view passes within
// max(1.5 floor, floor + 2 %). --model auto (the default) inverts both models at once
// (each fit is the one it gets alone) and reports each, then auto's choice; --stages
// quick (the default) runs a quarter of the inversion's default work. Prints each fit's
// parameters, errors and time as it goes, then a markdown table; --json writes every
// number (standard errors, loose directions and warnings included).
#include <algorithm>
#include <array>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <map>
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
using inverse::FiberParams;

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
    // Last, so that the cases above keep their seeds: a thread-BCSDF thread whose fibers
    // have a cuticle tilt, which the thread model can represent exactly.
    for (const bool backlit : {false, true}) {
        ThreadParams<double, 3> tilted = threads[0].second;
        tilted.tilt = 3;
        cases.push_back(
            {std::string("thread-sim3d-dyed-tilt3") + (backlit ? "-5v" : "-4v"), 'c',
             inverse::synthetic_thread(), tilted, backlit});
    }
    return cases;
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

/// "(r, g, b)" of the sigma_a in \p params (named_values()).
std::string sigma_a_text(const nlohmann::ordered_json& params) {
    return fmt::format("({:.2f}, {:.2f}, {:.2f})", params["sigma_a_r"].get<double>(),
                       params["sigma_a_g"].get<double>(),
                       params["sigma_a_b"].get<double>());
}

/// \brief Issue 19's criteria for a Chiang fiber recovered by the Chiang model, on
/// parameter_errors(): sigma_a within 10 %, beta_m and beta_n within 0.03, the tilt
/// within 0.5 degrees.
bool chiang_recovered(const nlohmann::ordered_json& errors) {
    bool ok = true;
    for (const auto& [name, e] : errors.items())
        ok = ok
             && e.get<double>() <= (name.starts_with("sigma_a") ? 0.10
                                    : name == "alpha"           ? 0.5
                                                                : 0.03);
    return ok;
}

/// The process's CPU time in seconds, all threads together.
double cpu_seconds() {
    return double(std::clock()) / CLOCKS_PER_SEC;
}

/// One model fitted to a case's training photos.
struct Inversion {
    std::string model;
    FiberParams params;
    double loss = 0;
    double seconds = 0;  ///< wall time of its optimisation steps
    nlohmann::ordered_json uncertainty, validation;
};

/// One inversion of a case's photos: every model fitted, auto's choice, the warnings.
struct CaseInversion {
    std::vector<Inversion> fits;
    std::string chosen;  ///< the kept model
    std::vector<std::string> warnings;
    double seconds = 0, cpu_seconds = 0;
    std::string failure;  ///< the Error's message if it threw
};

/// \brief inverse::invert() of \p photos' training photos, validated on its held-out
/// ones. Each model's time is the wall time from one progress step to the next while
/// it is the model stepped (its validation renders go to the next model's first step).
CaseInversion invert_case(const inverse::ValidationCapture& photos,
                          inverse::InvertOptions options) {
    std::map<std::string, double> seconds;
    Timer step;
    options.heldout = &photos.heldout;
    options.progress = [&](const inverse::InvertStep& s) {
        seconds[std::string(s.model)] += step.seconds();
        step.restart();
    };
    CaseInversion out;
    Timer timer;
    const double cpu = cpu_seconds();
    try {
        const inverse::InvertResult r = inverse::invert(photos.training, options);
        for (const inverse::ModelFit& f : r.fits) {
            Inversion inv;
            inv.model = inverse::model_name(f.params);
            inv.params = f.params;
            inv.loss = f.loss;
            inv.seconds = seconds[inv.model];
            for (const inverse::ParameterError& e : f.uncertainty.parameters)
                inv.uncertainty["standard_errors"][e.name] = e.standard_error;
            for (const inverse::LooseDirection& d : f.uncertainty.loose)
                inv.uncertainty["loose"].push_back(d.describe());
            for (const inverse::ViewError& v : f.validation)
                inv.validation[v.name] = v.relative_rms;
            out.fits.push_back(std::move(inv));
        }
        out.chosen = std::string(inverse::model_name(r.best().params));
        out.warnings = r.warnings;
    } catch (const Error& e) {
        out.failure = e.message();
    }
    out.seconds = timer.seconds();
    out.cpu_seconds = cpu_seconds() - cpu;
    return out;
}

bool passes(double error, double floor) {
    return error <= std::max(1.5 * floor, floor + 0.02);
}

struct Settings {
    int size = 128, spp = 64, compare = 4;
    std::string stages = "quick", model = "auto";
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
    const render::Material truth = inverse::fiber_material(c.truth);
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

/// The JSON record of case \p c with what every record holds.
nlohmann::ordered_json case_record(const Case& c, const CaseInversion& run,
                                   const Settings& s) {
    bool warned = false;
    for (const std::string& w : run.warnings)
        warned = warned || w.find("backlit") != std::string::npos;
    return {{"case", c.name},
            {"group", std::string(1, c.group)},
            {"train_backlit", c.train_backlit},
            {"truth_model", std::string(inverse::model_name(c.truth))},
            {"truth", named_values(c.truth)},
            {"warnings", run.warnings},
            {"backlit_warning", warned},
            {"chosen", run.chosen},
            {"run_seconds", run.seconds},
            {"run_cpu_seconds", run.cpu_seconds},
            {"stages", s.stages},
            {"photo_size", s.size},
            {"photo_spp", s.spp},
            {"compare_downsample", s.compare}};
}

/// \brief The prediction of \p inv against the photos of case \p c: every view's
/// error against its floor, the parameters against the truth. Prints it.
nlohmann::ordered_json evaluate(const Case& c, const CasePhotos& p, const Inversion& inv,
                                const CaseInversion& run, const Settings& s) {
    nlohmann::ordered_json record = case_record(c, run, s);
    record["model"] = inv.model;
    record["seconds"] = inv.seconds;
    std::optional<render::Material> predicted;
    try {
        predicted = inverse::fiber_material(inv.params);
    } catch (const Error& e) {
        record["failure"] = "the inverted parameters are refused: " + e.message();
        std::printf("  %s model: %s\n", inv.model.c_str(),
                    record["failure"].get<std::string>().c_str());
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
    std::string held_text, train_text;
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
    }
    for (std::size_t i = 0; i < p.photos.training.photos.size(); ++i) {
        const std::string& name = p.photos.training.photos[i].name;
        views[name] = {{"trained", true},
                       {"error", error_training[i]},
                       {"floor", p.floor_training[i]}};
        train_text += fmt::format(" {} {:.2f}% (floor {:.2f}%)", name,
                                  100 * error_training[i], 100 * p.floor_training[i]);
    }
    const nlohmann::ordered_json errors = parameter_errors(c.truth, inv.params),
                                 recovered = named_values(inv.params);
    std::string params_text;
    for (const auto& [name, v] : recovered.items())
        params_text += fmt::format(" {} {:.4g}", name, v.get<double>());
    std::printf(
        "  %s model: %.1f s, loss %.4g\n    held out:%s\n    training:%s\n    "
        "parameters:%s\n    against the truth: %s\n",
        inv.model.c_str(), inv.seconds, inv.loss, held_text.c_str(), train_text.c_str(),
        params_text.c_str(), error_summary(errors).c_str());
    record["params"] = recovered;
    record["parameter_error"] = errors;
    if (!errors.empty() && inv.model == "chiang")
        record["parameters_pass"] = chiang_recovered(errors);
    record["loss"] = inv.loss;
    record["uncertainty"] = inv.uncertainty;
    record["validation"] = inv.validation;
    record["views"] = views;
    record["heldout_pass"] = all_pass;
    return record;
}

/// The markdown row of one record (evaluate()).
std::string table_row(const nlohmann::ordered_json& r) {
    const std::string model = r["model"] == "auto" && r["chosen"] != ""
                                  ? "auto → " + r["chosen"].get<std::string>()
                                  : r["model"].get<std::string>();
    const std::string warned = r["backlit_warning"].get<bool>() ? "yes" : "no";
    if (r.contains("failure"))
        return fmt::format("| {} | {} | {} | failed: {} | | | | | {} | {:.0f} s |\n",
                           r["case"].get<std::string>(), model, sigma_a_text(r["truth"]),
                           r["failure"].get<std::string>(), warned,
                           r["seconds"].get<double>());
    std::string held;
    double train_hi = 0, train_floor = 0;
    for (const auto& [name, v] : r["views"].items()) {
        const double e = v["error"].get<double>(), f = v["floor"].get<double>();
        if (v["trained"].get<bool>()) {
            train_hi = std::max(train_hi, e);
            train_floor = std::max(train_floor, f);
        } else {
            held += fmt::format("{} {:.1f}/{:.1f}{} ", name, 100 * e, 100 * f,
                                v["pass"].get<bool>() ? "" : " ✗");
        }
    }
    std::string params = error_summary(r["parameter_error"]);
    if (r.contains("parameters_pass"))
        params += r["parameters_pass"].get<bool>() ? " ✓" : " ✗";
    return fmt::format(
        "| {} | {} | {} | {} | {}| {:.1f} % ({:.1f} %) | {} | {} | {} | "
        "{:.0f} s |\n",
        r["case"].get<std::string>(), model, sigma_a_text(r["truth"]),
        sigma_a_text(r["params"]), held, 100 * train_hi, 100 * train_floor, params,
        r["heldout_pass"].get<bool>() ? "yes" : "no", warned, r["seconds"].get<double>());
}

}  // namespace

int main(int argc, char** argv) {
    Settings settings;
    std::string json_path, only, group;
    const char* usage =
        "usage: invert_models [--size N] [--spp S] [--compare D] [--stages "
        "quick|default]\n"
        "                     [--model auto|thread|chiang] [--case NAME] [--group "
        "a|b|c]\n"
        "                     [--json FILE]\n"
        "Inversions of known fibers and threads against the truth and the renders' noise "
        "floor (bench/invert_models.cpp).\n";
    bench::parse_flags(argc, argv, usage,
                       {{"--size", bench::into(settings.size)},
                        {"--spp", bench::into(settings.spp)},
                        {"--compare", bench::into(settings.compare)},
                        {"--stages", bench::into(settings.stages)},
                        {"--model", bench::into(settings.model)},
                        {"--case", bench::into(only)},
                        {"--group", bench::into(group)},
                        {"--json", bench::into(json_path)}});
    const std::vector<Case> cases = all_cases();
    bool known = only.empty();
    for (const Case& c : cases) known = known || c.name == only;
    inverse::InvertOptions options;
    try {
        options.model = inverse::parse_model_choice(settings.model);
    } catch (const Error&) {
        known = false;
    }
    if (!known || !(group.empty() || group == "a" || group == "b" || group == "c")
        || !(settings.stages == "quick" || settings.stages == "default")) {
        std::fprintf(stderr,
                     "invert_models: error: no case '%s' in group '%s', stages '%s' or "
                     "model '%s'\n%s",
                     only.c_str(), group.c_str(), settings.stages.c_str(),
                     settings.model.c_str(), usage);
        return 2;
    }
    // quick: the thread inverted with the Chiang fiber's stages, a quarter of its
    // default work (InvertOptions), for the many cases.
    if (settings.stages == "quick") options.stages = options.chiang_stages;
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
                    c.name.c_str(), std::string(inverse::model_name(c.truth)).c_str(),
                    sigma_a_text(named_values(c.truth)).c_str(), render_timer.seconds());
        std::fflush(stdout);
        options.seed = 1000 * k + 7;
        CaseInversion run = invert_case(photos.photos, options);
        // Auto fails if either model throws: then each alone, for what the other gives.
        for (const inverse::ModelChoice alone :
             {inverse::ModelChoice::Thread, inverse::ModelChoice::Chiang}) {
            if (options.model != inverse::ModelChoice::Auto || run.failure.empty()) break;
            inverse::InvertOptions single = options;
            single.model = alone;
            const CaseInversion r = invert_case(photos.photos, single);
            std::printf("  %s alone: %.1f s%s%s\n",
                        std::string(inverse::model_choice_name(alone)).c_str(), r.seconds,
                        r.failure.empty() ? "" : ", failed: ", r.failure.c_str());
            run.fits.insert(run.fits.end(), r.fits.begin(), r.fits.end());
            for (const std::string& w : r.warnings)
                if (std::find(run.warnings.begin(), run.warnings.end(), w)
                    == run.warnings.end())
                    run.warnings.push_back(w);
        }
        // The thread model without its tilt, on the tilted single fibers: what the tilt
        // adds (the "with tilt beats it without").
        const bool tilted =
            (c.group == 'a' && c.name.find("tilt4") != std::string::npos)
            || (c.group == 'c' && c.name.find("tilt") != std::string::npos);
        if (tilted && options.model == inverse::ModelChoice::Auto) {
            inverse::InvertOptions untilted = options;
            untilted.model = inverse::ModelChoice::Thread;
            untilted.free_tilt = false;
            CaseInversion r = invert_case(photos.photos, untilted);
            for (Inversion& inv : r.fits) inv.model = "thread-no-tilt";
            std::printf("  thread without tilt: %.1f s%s%s\n", r.seconds,
                        r.failure.empty() ? "" : ", failed: ", r.failure.c_str());
            run.fits.insert(run.fits.end(), r.fits.begin(), r.fits.end());
        }
        std::printf("  inverted (%s) in %.1f s, %.0f s CPU%s%s\n", settings.model.c_str(),
                    run.seconds, run.cpu_seconds,
                    run.failure.empty() ? "" : ": failed: ", run.failure.c_str());
        for (const std::string& w : run.warnings)
            std::printf("  warning: %s\n", w.c_str());
        if (!run.failure.empty()) {
            nlohmann::ordered_json record = case_record(c, run, settings);
            record["model"] = settings.model;
            record["seconds"] = run.seconds;
            record["failure"] = run.failure;
            table += table_row(record);
            report.push_back(record);
        }
        std::optional<nlohmann::ordered_json> automatic;  // auto's row: the kept fit
        for (const Inversion& inv : run.fits) {
            report.push_back(evaluate(c, photos, inv, run, settings));
            table += table_row(report.back());
            if (settings.model == "auto" && inv.model == run.chosen) {
                automatic = report.back();
                (*automatic)["model"] = "auto";
                (*automatic)["seconds"] = run.seconds;
            }
            std::fflush(stdout);
        }
        if (automatic) {
            table += table_row(*automatic);
            report.push_back(*automatic);
        }
    }
    std::printf(
        "\n| case | model | true σa | inverted σa | held out: error / floor (%%) | "
        "training: worst (floor) | parameters off by | held out pass | backlit warning | "
        "time |\n|---|---|---|---|---|---|---|---|---|---|\n%s\ntotal %.0f s\n",
        table.c_str(), total.seconds());
    if (!json_path.empty()) std::ofstream(json_path) << report.dump(2) << "\n";
    return 0;
}
