#include <algorithm>
#include <optional>
#include <vector>

#include <loom/core/parallel.h>
#include <loom/core/progress.h>
#include <loom/render/pixel_loop.h>

namespace loom::render {

int PixelLoop::tiles() const {
    return ((width + k_tile - 1) / k_tile) * ((height + k_tile - 1) / k_tile);
}

int PixelLoop::run(
    const std::function<void(int tile, int x, int y, Rng& rng)>& pixel) const {
    const int tiles_x = (width + k_tile - 1) / k_tile, n = tiles();
    std::vector<char> done(std::size_t(n), 0);
    std::optional<ProgressBar> bar;
    if (!progress.empty()) bar.emplace(progress, std::uint64_t(n));
    parallel_for(std::uint64_t(n), [&](std::uint64_t index) {
        if (stop && stop->load(std::memory_order_relaxed)) return;
        const int tx = int(index % std::uint64_t(tiles_x)),
                  ty = int(index / std::uint64_t(tiles_x));
        for (int y = ty * k_tile; y < std::min(height, (ty + 1) * k_tile); ++y)
            for (int x = tx * k_tile; x < std::min(width, (tx + 1) * k_tile); ++x) {
                Rng rng(seed, std::uint64_t(y) * std::uint64_t(width) + std::uint64_t(x));
                pixel(int(index), x, y, rng);
            }
        done[index] = 1;
        if (bar) bar->advance();
    });
    int tiles_done = 0;
    for (char c : done) tiles_done += c;
    return tiles_done;
}

}  // namespace loom::render
