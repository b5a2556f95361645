#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include <loom/core/rng.h>

namespace loom::render {

/// \brief The walk over an image's pixels that every image estimate shares: 16 x 16
/// pixel tiles in parallel, the pixels of a tile in row order, every pixel's random
/// numbers from its own stream Rng(seed, y width + x), so that results are the same at
/// any thread count.
struct PixelLoop {
    int width = 0, height = 0;
    std::uint64_t seed = 0;
    std::string progress;  ///< the progress bar's label; empty: no progress bar
    const std::atomic<bool>* stop = nullptr;  ///< set to stop after the running tiles

    static constexpr int k_tile = 16;  ///< tile side in pixels
    int tiles() const;
    /// \brief Calls \p pixel(tile, x, y, rng) for every pixel of every tile not skipped
    /// by \p stop, with rng the pixel's stream; a body writes only what belongs to its
    /// pixel or its tile. Returns the number of tiles done.
    int run(const std::function<void(int tile, int x, int y, Rng& rng)>& pixel) const;
};

}  // namespace loom::render
