#include "cloth_outputs.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <spdlog/spdlog.h>

#include <loom/core/interrupt.h>
#include <loom/io/formats/image_file.h>
#include <loom/render/image_compare.h>
#include <loom/render/path_tracer.h>

namespace loom::app {

namespace {

namespace fs = std::filesystem;

render::Image render_cloth(const render::Scene& scene, std::uint64_t seed, int spp,
                           const std::atomic<bool>& stop) {
    const render::RenderResult img =
        render::render(scene, {.seed = seed, .spp = spp, .stop = &stop});
    if (img.tiles_done < img.tiles) throw Interrupted{};
    return img.image;
}

void write_exr_and_png(const render::Image& image, const fs::path& exr) {
    io::write_image(exr, image);
    io::write_image(fs::path(exr).replace_extension(".png"), image);
}

}  // namespace

render::Image write_cloth(const render::Scene& scene, const fs::path& exr,
                          const std::atomic<bool>& stop) {
    const render::RenderResult img = render::render(scene, {.seed = 1, .stop = &stop});
    write_exr_and_png(img.image, exr);
    if (img.tiles_done < img.tiles) throw Interrupted{};
    return img.image;
}

nlohmann::ordered_json compare_with_reference(const render::Scene& scene,
                                              const render::Image& cloth,
                                              const render::Scene& reference_scene,
                                              const fs::path& dir,
                                              const std::atomic<bool>& stop) {
    // Blocks of 1/32 of the image: 2.9 mm of cloth in scenes/fabric_cylinder.xml, where
    // a plain weave's repeat is 2 mm.
    const int block = std::max(1, scene.camera.width / 32);
    const std::vector<bool> mask = render::fabric_pixels(scene);
    const int half = std::max(1, scene.spp / 2);
    render::Image reference = render_cloth(reference_scene, 2, half, stop);
    const render::Image other = render_cloth(reference_scene, 3, half, stop);
    // The halves differ by twice the noise of their mean, and two renders of that
    // noise (the predicted cloth and the reference) by sqrt(2) times it.
    const double noise =
        render::compare_blocks(reference, other, mask, block).relative_rms
        / std::sqrt(2.0);
    for (std::size_t i = 0; i < reference.pixels.size(); ++i)
        reference.pixels[i] = (reference.pixels[i] + other.pixels[i]) * 0.5f;
    write_exr_and_png(reference, dir / "cloth_reference.exr");
    io::write_image(dir / "cloth_compare.png",
                    render::difference_sheet(cloth, reference, "predicted", "reference"));

    const render::BlockComparison d =
        render::compare_blocks(cloth, reference, mask, block);
    if (d.blocks > 0)
        spdlog::info(
            "predicted cloth against the reference yarns' cloth: mean colour x "
            "({:.3f}, {:.3f}, {:.3f}); {:.1f} % relative RMS over {} blocks of "
            "{}² px, noise alone: about {:.1f} % ({})",
            d.mean_ratio[0], d.mean_ratio[1], d.mean_ratio[2], 100 * d.relative_rms,
            d.blocks, block, 100 * noise, (dir / "cloth_compare.png").string());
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
            {"block_relative_rms_from_noise", noise}};
}

}  // namespace loom::app
