#include "inversion_outputs.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include <loom/core/atomic_file.h>
#include <loom/inverse/replay.h>
#include <loom/io/formats/image_file.h>
#include <loom/render/image_compare.h>

#include "plotting.h"

namespace loom::app {

std::vector<double> write_inversion_sheets(const inverse::Capture& capture,
                                           const fiber::ThreadParams<double, 3>& params,
                                           const std::filesystem::path& dir) {
    make_output_directory(dir);
    const fiber::ThreadBcsdf<float, 3> model(fiber::cast_params<float>(params));
    std::vector<double> errors;
    for (std::size_t k = 0; k < capture.photos.size(); ++k) {
        const inverse::Photo& photo = capture.photos[k];
        const inverse::ReplayImage r =
            inverse::record_photo(capture, photo, params, {.spp = 64, .seed = 5000 + k});
        render::Image rendered(r.width, r.height);
        rendered.pixels = inverse::replay(r, model);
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
