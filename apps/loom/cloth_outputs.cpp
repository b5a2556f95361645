#include "cloth_outputs.h"

#include <spdlog/spdlog.h>

#include <loom/io/formats/image_file.h>
#include <loom/render/image_compare.h>

namespace loom::app {

namespace fs = std::filesystem;

void write_cloth(const render::Image& image, const fs::path& exr) {
    io::write_image(exr, image);
    io::write_image(fs::path(exr).replace_extension(".png"), image);
}

nlohmann::ordered_json write_reference_cloth(const predict::ReferenceCloth& reference,
                                             const render::Image& cloth,
                                             const fs::path& dir) {
    write_cloth(reference.image, dir / "cloth_reference.exr");
    io::write_image(
        dir / "cloth_compare.png",
        render::difference_sheet(cloth, reference.image, "predicted", "reference"));
    const render::BlockComparison& d = reference.difference;
    const int block = reference.block;
    if (d.blocks > 0)
        spdlog::info(
            "predicted cloth against the reference yarns' cloth: mean colour x "
            "({:.3f}, {:.3f}, {:.3f}); {:.1f} % relative RMS over {} blocks of "
            "{}² px, noise alone: about {:.1f} % ({})",
            d.mean_ratio[0], d.mean_ratio[1], d.mean_ratio[2], 100 * d.relative_rms,
            d.blocks, block, 100 * reference.noise, (dir / "cloth_compare.png").string());
    else
        spdlog::warn(
            "the image leaves no block of {}² pixels wholly on the cloth to "
            "compare; raise --res",
            block);
    return {{"image", (dir / "cloth_reference.exr").string()},
            {"block_pixels", block},
            {"blocks", d.blocks},
            {"mean_colour_ratio", {d.mean_ratio[0], d.mean_ratio[1], d.mean_ratio[2]}},
            {"block_relative_rms", d.relative_rms},
            {"block_relative_rms_from_noise", reference.noise}};
}

}  // namespace loom::app
