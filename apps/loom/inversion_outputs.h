#pragma once

#include <filesystem>
#include <vector>

#include <loom/inverse/capture.h>
#include <loom/inverse/invert.h>

namespace loom::app {

/// \brief Per photo, `<dir>/<name>_sheet.png`: the photo, the thread rendered with the
/// inverted parameters (path replay at 16 spp, fresh samples) and their difference
/// |render - photo| x 4, side by side (sRGB). Returns each photo's relative RMS error
/// sqrt(sum |render - photo|^2 / sum |photo|^2) over its mask.
std::vector<double> write_inversion_sheets(const inverse::Capture& capture,
                                           const fiber::ThreadParams<double, 3>& params,
                                           const std::filesystem::path& dir);

/// \brief The loss of every iteration (all stages) as a log-scale curve, `<png>`, through
/// scripts/plot/loss.py; the losses also go to `<png>.json`.
void write_loss_plot(const std::vector<double>& losses, const std::filesystem::path& png);

}  // namespace loom::app
