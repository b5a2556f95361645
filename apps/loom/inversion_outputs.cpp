#include "inversion_outputs.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include <loom/core/atomic_file.h>
#include <loom/inverse/replay.h>
#include <loom/io/image_file.h>

#include "plotting.h"

namespace loom::app {

std::vector<double> write_inversion_sheets(const inverse::Capture& capture,
                                           const fiber::ThreadParams<double, 3>& params,
                                           const std::filesystem::path& dir) {
    std::filesystem::create_directories(dir);
    const fiber::ThreadBcsdf<float, 3> model(fiber::cast_params<float>(params));
    std::vector<double> errors;
    for (std::size_t k = 0; k < capture.photos.size(); ++k) {
        const inverse::Photo& photo = capture.photos[k];
        const inverse::ReplayImage r =
            inverse::record_photo(capture, photo, params, {.spp = 64, .seed = 5000 + k});
        const std::vector<Spectrum<float, 3>> img = inverse::replay(r, model);
        const int w = r.width, h = r.height;
        render::Image sheet(3 * w, h);
        double diff = 0, norm = 0;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const auto& p = photo.image(x, y);
                const auto& q = img[std::size_t(y) * std::size_t(w) + std::size_t(x)];
                const bool counts = !photo.mask || (*photo.mask)(x, y)[0] > 0.5f;
                Spectrum<float, 3> d;
                for (int c = 0; c < 3; ++c) {
                    d[c] = 4 * std::abs(q[c] - p[c]);
                    if (counts) {
                        diff += double(q[c] - p[c]) * double(q[c] - p[c]);
                        norm += double(p[c]) * double(p[c]);
                    }
                }
                sheet(x, y) = p;
                sheet(w + x, y) = q;
                sheet(2 * w + x, y) = d;
            }
        io::write_image(dir / (photo.name + "_sheet.png"), sheet);
        errors.push_back(norm > 0 ? std::sqrt(diff / norm) : 0.0);
    }
    return errors;
}

void write_loss_plot(const std::vector<double>& losses,
                     const std::filesystem::path& png) {
    const std::filesystem::path data = png.string() + ".json";
    write_file_atomic(data, nlohmann::json{{"losses", losses}}.dump() + "\n");
    run_plot_script("loss.py",
                    shell_quote(png.string()) + " " + shell_quote(data.string()),
                    "--loss-plot");
}

}  // namespace loom::app
