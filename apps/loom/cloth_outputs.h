#pragma once

#include <atomic>
#include <filesystem>

#include <nlohmann/json.hpp>

#include <loom/render/image.h>
#include <loom/render/scene.h>

namespace loom::app {

/// \brief The cloth of \p scene (scenes/fabric_cylinder.xml) rendered with seed 1 at the
/// scene's samples per pixel, written as \p exr and a PNG preview beside it. Throws
/// Interrupted if \p stop ends it early (the finished tiles are written).
render::Image write_cloth(const render::Scene& scene, const std::filesystem::path& exr,
                          const std::atomic<bool>& stop);

/// \brief Renders the cloth of \p reference_scene (the same scene with other yarns) as
/// `<dir>/cloth_reference.exr` and compares the predicted \p cloth of \p scene with it:
/// `<dir>/cloth_compare.png` (predicted | reference | |difference| x 4) and, returned for
/// the report, the mean-colour ratio and relative RMS difference over blocks of 1/32 of
/// the image wholly on the cloth (render::compare_blocks), with the part the renders'
/// noise alone makes. The reference is rendered as two halves with independent seeds
/// (2, 3; the predicted cloth has seed 1), and how far the halves differ gives that
/// noise. Throws Interrupted if \p stop ends it early.
nlohmann::ordered_json compare_with_reference(const render::Scene& scene,
                                              const render::Image& cloth,
                                              const render::Scene& reference_scene,
                                              const std::filesystem::path& dir,
                                              const std::atomic<bool>& stop);

}  // namespace loom::app
