#include "inversion_outputs.h"

#include <cmath>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <loom/core/atomic_file.h>
#include <loom/inverse/replay.h>
#include <loom/io/formats/image_file.h>
#include <loom/io/schemas/capture_json.h>
#include <loom/render/image_compare.h>

#include "arguments.h"
#include "plotting.h"

namespace loom::app {

namespace {

std::string describe_params(const fiber::ThreadParams<double, 3>& t) {
    const fiber::ScaleFactors<double>& f = t.scale;
    const std::string scale =
        f.form == fiber::ScaleForm::Constant
            ? fmt::format("lambda ({:.3f}, {:.3f}, {:.3f})", f.lambda[0], f.lambda[1],
                          f.lambda[2])
            : fmt::format(
                "r0 ({:.3f}, {:.3f}, {:.3f}) r1a {:.3f} r2 ({:.3f}, {:.3f}, "
                "{:.3f})",
                f.r0a, f.r0b, f.r0c, f.r1a, f.r2a, f.r2b, f.r2c);
    return fmt::format(
        "thread: sigma_a ({:.3f}, {:.3f}, {:.3f}) alpha ({:.3f}, {:.3f}, {:.3f}) "
        "beta ({:.3f}, {:.3f}, {:.3f}) tilt {:.2f} deg {} eta {:.3f}",
        t.sigma_a[0], t.sigma_a[1], t.sigma_a[2], t.beta_m[0], t.beta_m[1], t.beta_m[2],
        t.beta_n[0], t.beta_n[1], t.beta_n[2], t.tilt, scale, t.eta);
}

std::string describe_params(const fiber::ChiangParams<double, 3>& c) {
    return fmt::format(
        "chiang: sigma_a ({:.3f}, {:.3f}, {:.3f}) beta_m {:.3f} beta_n {:.3f} tilt "
        "{:.2f} deg eta {:.3f}",
        c.sigma_a[0], c.sigma_a[1], c.sigma_a[2], c.beta_m, c.beta_n, c.alpha, c.eta);
}

/// "backlit 3.4 %, oblique 2.0 %".
std::string view_errors(const std::vector<inverse::ViewError>& errors) {
    std::string out;
    for (const inverse::ViewError& v : errors)
        out += fmt::format("{}{} {:.2f} %", out.empty() ? "" : ", ", v.name,
                           100 * v.relative_rms);
    return out;
}

std::string validation_kind(const inverse::ModelFit& fit) {
    return fit.rotation ? "in rotation" : "held out";
}

}  // namespace

void add_model_options(CLI::App& cmd, ModelArgs& args) {
    cmd.add_option("--model", args.model,
                   "The fiber model inverted: the thread BCSDF, one Chiang fiber, or "
                   "both, keeping the one that predicts unseen views better")
        ->check(CLI::IsMember({"thread", "chiang", "auto"}))
        ->capture_default_str();
    cmd.add_option("--eta", args.eta, "The fibers' index of refraction")
        ->check(finite_number())
        ->check(CLI::Range(1.0001, 4.0))
        ->capture_default_str();
    cmd.add_flag("--free-eta", args.free_eta, "Invert the index of refraction too");
    cmd.add_option("--heldout", args.heldout,
                   "Photos not trained on (loom.capture/1): each model is validated on "
                   "them");
}

void apply_model_options(const ModelArgs& args, inverse::InvertOptions& options,
                         inverse::Capture& heldout) {
    options.model = inverse::parse_model_choice(args.model);
    options.initial.eta = args.eta;
    options.initial_chiang.eta = args.eta;
    options.free_eta = args.free_eta;
    if (!args.heldout.empty()) {
        heldout = io::read_capture_file(args.heldout);
        options.heldout = &heldout;
    }
}

std::string describe(const inverse::FiberParams& params) {
    return std::visit([](const auto& p) { return describe_params(p); }, params);
}

void log_inversion(const inverse::InvertResult& r) {
    for (std::size_t k = 0; k < r.fits.size(); ++k) {
        const inverse::ModelFit& f = r.fits[k];
        spdlog::info("{}{}", describe(f.params),
                     r.fits.size() > 1 && k == r.chosen ? " (kept)" : "");
        std::string errors;
        for (const inverse::ParameterError& e : f.uncertainty.parameters)
            errors += fmt::format("{}{} {:.4g} +- {:.2g}", errors.empty() ? "" : ", ",
                                  e.name, e.value, e.standard_error);
        if (!errors.empty()) spdlog::info("  standard errors: {}", errors);
        spdlog::info("  loss {:.5g} after {} iterations{}", f.loss, f.iterations,
                     f.validation.empty()
                         ? std::string()
                         : fmt::format("; validation {} ({}): mean {:.2f} %",
                                       view_errors(f.validation), validation_kind(f),
                                       100 * f.validation_error()));
    }
    for (const std::string& w : r.warnings) spdlog::warn("{}", w);
}

std::string summary_line(const inverse::InvertResult& r, double seconds) {
    const inverse::ModelFit& f = r.best();
    std::string line =
        fmt::format("{} model, loss {:.4g}", inverse::model_name(f.params), f.loss);
    if (!f.validation.empty())
        line += fmt::format("; {}: {}", validation_kind(f), view_errors(f.validation));
    if (r.fits.size() > 1) {
        const inverse::ModelFit& other = r.fits[1 - r.chosen];
        line += fmt::format(" (mean {:.2f} %; {} model {:.2f} %)",
                            100 * f.validation_error(), inverse::model_name(other.params),
                            100 * other.validation_error());
    }
    return line + fmt::format("; {:.1f} s", seconds);
}

nlohmann::ordered_json inversion_report(const inverse::InvertResult& r) {
    nlohmann::ordered_json fits = nlohmann::ordered_json::array();
    for (const inverse::ModelFit& f : r.fits) {
        nlohmann::ordered_json fit = {{"model", inverse::model_name(f.params)},
                                      {"loss", f.loss},
                                      {"iterations", f.iterations},
                                      {"complete", f.complete}};
        if (!f.validation.empty()) {
            nlohmann::ordered_json views = nlohmann::ordered_json::object();
            for (const inverse::ViewError& v : f.validation)
                views[v.name] = v.relative_rms;
            fit["validation"] = {{"kind", f.rotation ? "rotation" : "heldout"},
                                 {"mean_relative_rms", f.validation_error()},
                                 {"relative_rms_per_view", views}};
        }
        nlohmann::ordered_json errors = nlohmann::ordered_json::object();
        for (const inverse::ParameterError& e : f.uncertainty.parameters)
            errors[e.name] = {{"value", e.value}, {"standard_error", e.standard_error}};
        fit["standard_errors"] = errors;
        nlohmann::ordered_json loose = nlohmann::ordered_json::array();
        for (const inverse::LooseDirection& d : f.uncertainty.loose) {
            nlohmann::ordered_json weights = nlohmann::ordered_json::object();
            for (const auto& [name, w] : d.weights) weights[name] = w;
            loose.push_back({{"weights", weights}, {"relative_error", d.relative_error}});
        }
        fit["undetermined"] = loose;
        fits.push_back(fit);
    }
    return {{"model", inverse::model_name(r.best().params)},
            {"complete", r.complete},
            {"fits", fits},
            {"warnings", r.warnings}};
}

std::vector<double> write_inversion_sheets(const inverse::Capture& capture,
                                           const inverse::FiberParams& params,
                                           const std::filesystem::path& dir) {
    make_output_directory(dir);
    std::vector<double> errors;
    for (std::size_t k = 0; k < capture.photos.size(); ++k) {
        const inverse::Photo& photo = capture.photos[k];
        render::Image rendered;
        std::visit(
            [&](const auto& p) {
                const inverse::ReplayImage r = inverse::record_photo(
                    capture, photo, p, {.spp = 64, .seed = 5000 + k});
                rendered = render::Image(r.width, r.height);
                const auto pf = fiber::cast_params<float>(p);
                rendered.pixels = inverse::replay(
                    r, fiber::model_of_t<std::remove_const_t<decltype(pf)>>(pf));
            },
            params);
        std::vector<bool> counts(rendered.pixels.size(), true);
        if (photo.mask)
            for (std::size_t i = 0; i < counts.size(); ++i)
                counts[i] = photo.mask->pixels[i][0] > 0.5f;
        io::write_image(
            dir / (photo.name + "_sheet.png"),
            render::difference_sheet(photo.image, rendered, "photo", "render"));
        errors.push_back(
            render::compare_blocks(rendered, photo.image, counts, 1).relative_rms);
    }
    return errors;
}

void write_loss_plot(const std::vector<double>& losses,
                     const std::filesystem::path& png) {
    const std::filesystem::path data = png.string() + ".json";
    write_file_atomic(data, nlohmann::json{{"losses", losses}}.dump() + "\n");
    run_plot_script("loss.py",
                    shell_quote(png.string()) + " " + shell_quote(data.string()), png);
}

}  // namespace loom::app
