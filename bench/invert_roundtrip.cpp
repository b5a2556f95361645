// The round-trip validation of issue 9: for several known thread BCSDFs, photos of the
// synthetic capture (inverse/synthetic.h; six training views) are path-traced with all
// bounces, without noise to speak of (--clean-spp, default 512) and with noise
// (--noisy-spp, default 32), inverted from the default initial values, and compared:
//
//   build/bench/invert_roundtrip [--size N] [--clean-spp S] [--noisy-spp S] [--sets K]
//                                [--set NAME] [--scatterings N] [--json FILE]
//
// Prints, per set and noise level, each parameter's relative error, the inverted thread's
// appearance difference from the true one in the two held-out views and the six training
// views (common-sample replays at 256 spp, up to 8 scattering events), and the
// inversion's time; at the end, docs/inversion.md's table (markdown). --noisy-spp 0
// skips the noisy photos; --scatterings sets the inversion's replay depth (default 6).
#include <array>
#include <cstdio>
#include <fstream>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <loom/core/timer.h>
#include <loom/inverse/invert.h>
#include <loom/inverse/synthetic.h>

#include "bench_args.h"

namespace {

using loom::fiber::ThreadParams;

struct Set {
    const char* name;
    ThreadParams<double, 3> params;
};

ThreadParams<double, 3> thread(std::array<double, 3> sigma_a, std::array<double, 3> alpha,
                               std::array<double, 3> beta, std::array<double, 3> lambda) {
    ThreadParams<double, 3> t;
    t.sigma_a = loom::Spectrum<double, 3>(sigma_a[0], sigma_a[1], sigma_a[2]);
    t.beta_m = alpha;
    t.beta_n = beta;
    t.scale.lambda = lambda;
    return t;
}

}  // namespace

int main(int argc, char** argv) {
    using namespace loom;
    int size = 128, clean_spp = 512, noisy_spp = 32, sets = 3;
    loom::inverse::InvertOptions options;
    options.model = loom::inverse::ModelChoice::Thread;  // threads of known parameters
    std::string json_path, only;
    const auto text = [](std::string& v) {
        return [&v](const std::string& s) { v = s; };
    };
    bench::parse_flags(argc, argv,
                       "usage: invert_roundtrip [--size N] [--clean-spp S] [--noisy-spp "
                       "S] [--sets K]\n"
                       "                        [--set NAME] [--scatterings N] [--json "
                       "FILE]\n"
                       "Round trips of known threads through photos and the inversion "
                       "(bench/invert_roundtrip.cpp).\n",
                       {{"--size", bench::into(size)},
                        {"--clean-spp", bench::into(clean_spp)},
                        {"--noisy-spp", bench::into(noisy_spp)},
                        {"--sets", bench::into(sets)},
                        {"--json", text(json_path)},
                        {"--set", text(only)},
                        {"--scatterings", bench::into(options.vertices)}});
    const std::vector<Set> all = {
        // scenes/thread_sim3d.json (fitted to the 3D simulation), dyed
        {"sim3d-dyed", thread({0.15, 0.6, 1.4}, {0.375, 0.165, 0.239},
                              {0.994, 0.804, 0.307}, {0.286, 0.279, 0.067})},
        {"dark-glossy",
         thread({1.5, 1.0, 0.5}, {0.15, 0.1, 0.2}, {0.5, 0.6, 0.3}, {0.35, 0.25, 0.1})},
        {"bright-matte",
         thread({0.05, 0.1, 0.3}, {0.5, 0.4, 0.45}, {0.9, 0.9, 0.6}, {0.2, 0.55, 0.1})},
    };
    const std::vector<std::string> names = inverse::parameter_names();
    nlohmann::ordered_json report = nlohmann::json::array();
    std::string table;  // markdown, one row per inversion
    for (int s = 0; s < sets && s < int(all.size()); ++s) {
        const Set& set = all[std::size_t(s)];
        if (!only.empty() && only != set.name) continue;
        const render::Material material = render::FiberMaterial{
            fiber::ThreadBcsdf<Float, 3>(fiber::cast_params<Float>(set.params))};
        inverse::Capture training = inverse::synthetic_capture(size, false);
        const inverse::Capture held_out = inverse::synthetic_capture(size, true);
        for (const int spp : {clean_spp, noisy_spp}) {
            if (spp <= 0) continue;
            inverse::render_photos(training, material, spp, 1000 * std::uint64_t(s));
            Timer timer;
            const inverse::InvertResult r = inverse::invert(training, options);
            const double seconds = timer.seconds();
            const auto& inverted = std::get<ThreadParams<double, 3>>(r.best().params);
            const std::vector<double> want = fiber::pack(set.params),
                                      got = fiber::pack(inverted);
            nlohmann::ordered_json errors;
            std::string line;
            for (std::size_t i = 0; i < want.size(); ++i) {
                // Relative, or absolute for a parameter that is 0 (the tilt).
                const double e =
                    std::abs(got[i] - want[i]) / (want[i] != 0 ? std::abs(want[i]) : 1.0);
                errors[names[i]] = e;
                line += fmt::format(" {} {:.3f}->{:.3f} ({:.0f}%)", names[i], want[i],
                                    got[i], 100 * e);
            }
            nlohmann::ordered_json views;
            std::string held, train;
            for (const inverse::Capture* c :
                 std::array<const inverse::Capture*, 2>{&held_out, &training})
                for (const inverse::Photo& p : c->photos) {
                    const double d = inverse::appearance_difference(*c, p, inverted,
                                                                    set.params, 256, 77);
                    views[p.name] = d;
                    (c == &held_out ? held : train) +=
                        fmt::format(" {} {:.2f}%", p.name, 100 * d);
                }
            // The row of docs/inversion.md's table: the largest error per group.
            auto worst = [&](std::size_t from, std::size_t to) {
                double e = 0;
                for (std::size_t i = from; i < to; ++i)
                    e = std::max(e, errors[names[i]].get<double>());
                return 100 * e;
            };
            double train_lo = Infinity, train_hi = 0;
            for (const inverse::Photo& p : training.photos) {
                train_lo = std::min(train_lo, 100 * views[p.name].get<double>());
                train_hi = std::max(train_hi, 100 * views[p.name].get<double>());
            }
            table += fmt::format(
                "| {} | {} spp | {:.2f} % | {:.2f} % | {:.2f}–{:.2f} % | σa ≤ {:.0f} %, "
                "α β "
                "≤ {:.0f} %, λ ≤ {:.0f} % | {:.0f} s |\n",
                set.name, spp, 100 * views[held_out.photos[0].name].get<double>(),
                100 * views[held_out.photos[1].name].get<double>(), train_lo, train_hi,
                worst(0, 3), worst(3, 9), worst(9, 12), seconds);
            std::printf(
                "%s, photos at %d spp: inverted in %.1f s, loss %.4g\n  held out:%s\n  "
                "training:%s\n  parameters:%s\n",
                set.name, spp, seconds, r.best().loss, held.c_str(), train.c_str(),
                line.c_str());
            std::fflush(stdout);
            report.push_back({{"set", set.name},
                              {"photo_spp", spp},
                              {"seconds", seconds},
                              {"loss", r.best().loss},
                              {"relative_parameter_error", errors},
                              {"appearance_difference", views}});
        }
    }
    std::printf(
        "\n| thread | photos | held out: %s | %s | training views | parameters off "
        "by | inversion |\n|---|---|---|---|---|---|---|\n%s",
        inverse::synthetic_views(size, true)[0].name.c_str(),
        inverse::synthetic_views(size, true)[1].name.c_str(), table.c_str());
    if (!json_path.empty()) std::ofstream(json_path) << report.dump(2) << "\n";
    return 0;
}
