#pragma once

#include <filesystem>

#include <nlohmann/json.hpp>

#include <loom/predict/predict.h>
#include <loom/render/image.h>

namespace loom::app {

/// \brief Writes the cloth \p image as \p exr and a PNG preview beside it.
void write_cloth(const render::Image& image, const std::filesystem::path& exr);

/// \brief Writes the cloth of the reference yarns \p reference as
/// `<dir>/cloth_reference.exr` (and PNG) and `<dir>/cloth_compare.png` (the predicted \p
/// cloth | reference | |difference| x 4), logs the comparison and returns it for the
/// report: the mean-colour ratio and relative RMS difference over blocks wholly on the
/// cloth, with the part the renders' noise alone makes.
nlohmann::ordered_json write_reference_cloth(const predict::ReferenceCloth& reference,
                                             const render::Image& cloth,
                                             const std::filesystem::path& dir);

}  // namespace loom::app
