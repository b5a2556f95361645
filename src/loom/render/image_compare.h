#pragma once

#include <string_view>
#include <vector>

#include <loom/math/spectrum.h>
#include <loom/render/image.h>
#include <loom/render/scene.h>

namespace loom::render {

/// \brief Which pixels of the scene's camera view show a two-scale fabric: the ray
/// through each pixel's centre meets a shape with a fabric first. Row-major, as Image.
std::vector<bool> fabric_pixels(const Scene& scene);

/// How an image differs from a reference over square blocks of pixels (compare_blocks).
struct BlockComparison {
    RGB mean_ratio{0};  ///< per channel, sum of image / sum of reference
    /// sqrt(sum |mean_image - mean_reference|^2 / sum |mean_reference|^2) over the blocks
    double relative_rms = 0;
    int blocks = 0;  ///< blocks compared (0: none lies in the mask)
};

/// \brief Compares \p image with \p reference at the scale of \p block x \p block
/// pixels: the blocks of the grid from the top-left corner that lie wholly in \p mask,
/// each by its mean colour. Averaging first is what a viewer farther away sees, and it
/// cuts the pixel noise of two Monte Carlo renders by the block's side. With no block
/// in the mask, blocks is 0 and the ratios and error are 0; a reference channel (or
/// the whole reference) that is black there gives a ratio (or an error) of 0. With
/// \p block 1 the error is the masked relative RMS error of the pixels.
///
/// Throws Error for images of different sizes, a mask of another size, or a block
/// side < 1.
BlockComparison compare_blocks(const Image& image, const Image& reference,
                               const std::vector<bool>& mask, int block);

/// The label of a difference sheet's third panel.
inline constexpr std::string_view k_difference_label = "|difference| x4";

/// \brief \p left | \p right | |left - right| x 4, side by side (one image three times
/// as wide): how photo and render, or prediction and reference, are shown together.
/// Each panel is labelled in its top-left corner (\p left_label, \p right_label,
/// k_difference_label) in the built-in bitmap font (bitmap_text.h), white on a black
/// box, where the label fits in the panel; every other pixel is the images' own.
/// Throws Error for images of different sizes.
Image difference_sheet(const Image& left, const Image& right, std::string_view left_label,
                       std::string_view right_label);

}  // namespace loom::render
