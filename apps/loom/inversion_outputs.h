#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <loom/inverse/capture.h>
#include <loom/inverse/invert.h>

namespace loom::app {

/// \brief The inversion's options that `loom invert` and `loom predict` share: the
/// model, the fiber's index and whether it is inverted, the held-out photos.
struct ModelArgs {
    std::string model = "auto";
    double eta = 1.55;
    bool free_eta = false;
    std::string heldout;  ///< a loom.capture/1 file, or empty
};

/// Adds --model, --eta, --free-eta and --heldout to \p cmd.
void add_model_options(CLI::App& cmd, ModelArgs& args);

/// \brief Sets \p options' model, eta (both models' initial index) and free_eta from
/// \p args; reads args.heldout into \p heldout (if given) and points the options at it.
void apply_model_options(const ModelArgs& args, inverse::InvertOptions& options,
                         inverse::Capture& heldout);

/// "sigma_a (0.150, ...) alpha (...) ..." or "sigma_a (...) beta_m ... tilt ...".
std::string describe(const inverse::FiberParams& params);

/// \brief Logs each fitted model (loss, validation, standard errors) and which was
/// kept, then every warning of \p r.
void log_inversion(const inverse::InvertResult& r);

/// \brief The summary of \p r on one line: the model kept, its loss, each validation
/// view's relative RMS error (held out or in rotation) and \p seconds.
std::string summary_line(const inverse::InvertResult& r, double seconds);

/// \brief The report of \p r: the model kept and, per fitted model, its loss, iterations,
/// validation errors by view, standard errors by parameter, loose directions; and the
/// warnings.
nlohmann::ordered_json inversion_report(const inverse::InvertResult& r);

/// \brief Per photo, `<dir>/<name>_sheet.png`: the photo, the thread rendered with the
/// inverted model (path replay at 64 spp, fresh samples) and their difference
/// |render - photo| x 4, side by side (sRGB). Returns each photo's relative RMS error
/// sqrt(sum |render - photo|^2 / sum |photo|^2) over its mask.
std::vector<double> write_inversion_sheets(const inverse::Capture& capture,
                                           const inverse::FiberParams& params,
                                           const std::filesystem::path& dir);

/// \brief The loss of every iteration (all stages) as a log-scale curve, `<png>`, through
/// scripts/plot/loss.py; the losses also go to `<png>.json`.
void write_loss_plot(const std::vector<double>& losses, const std::filesystem::path& png);

}  // namespace loom::app
