#pragma once

#include <cstddef>
#include <vector>

#include <loom/math/spectrum.h>

namespace loom::render {

/// \brief A linear-RGB image in float, row-major with the top row first (pixel (0, 0) is
/// the top-left corner, as in EXR's and PNG's storage order).
struct Image {
    int width = 0, height = 0;
    std::vector<Spectrum<float, 3>> pixels;  ///< width * height, row by row

    Image() = default;
    Image(int w, int h) : width(w), height(h), pixels(std::size_t(w) * std::size_t(h)) {}

    Spectrum<float, 3>& operator()(int x, int y) {
        return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)];
    }
    const Spectrum<float, 3>& operator()(int x, int y) const {
        return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)];
    }
};

}  // namespace loom::render
