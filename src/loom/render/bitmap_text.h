#pragma once

#include <string_view>

#include <loom/render/image.h>

namespace loom::render {

/// \brief The built-in bitmap font for panel labels: each glyph is 5 x 7 pixels in a
/// 5 x 8 cell (the eighth row holds descenders), characters 6 pixels apart. It has the
/// lower-case letters (upper case is drawn as lower case), the digits, space and
/// `| . , - + : % ( ) / = _ ?`; any other character is drawn as `?`.
inline constexpr int k_glyph_width = 5, k_glyph_height = 8, k_glyph_advance = 6;

/// Whether pixel (\p gx, \p gy) of \p c's glyph is set; false outside the 5 x 8 cell.
bool glyph_pixel(char c, int gx, int gy);

/// An axis-aligned rectangle of pixels, [x0, x1) x [y0, y1).
struct PixelRect {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    bool contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
};

/// \brief The pixels draw_label(image, \p x, \p y, \p text, \p scale) covers: the text
/// with one font pixel of margin, every font pixel \p scale x \p scale image pixels.
PixelRect label_rect(int x, int y, std::string_view text, int scale);

/// \brief Draws \p text with its box's top-left corner at (\p x, \p y): white glyphs on a
/// black box (label_rect), legible on any image; pixels outside the image are skipped and
/// no other pixel changes. Returns the box.
PixelRect draw_label(Image& image, int x, int y, std::string_view text, int scale);

}  // namespace loom::render
