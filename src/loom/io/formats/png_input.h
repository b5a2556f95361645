#pragma once

// Internal to loom_io: PNG decoding through libpng. Not part of the module's interface.

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace loom::io::detail {

/// A decoded PNG: sRGB samples, three per pixel, row after row from the top, in \p rgb8
/// for a file of up to 8 bits per sample, else in \p rgb16.
struct PngSamples {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgb8;
    std::vector<std::uint16_t> rgb16;
};

/// \brief Decodes the PNG file \p bytes (any colour type and bit depth, interlaced or
/// not; palettes expanded, grey made RGB, alpha dropped) with libpng, calling
/// \p check_size(width, height) with the header's size before anything of that size is
/// allocated (it throws to refuse it).
///
/// libpng is the decoder of record for untrusted PNGs (it is fuzzed continuously
/// upstream); stb_image 2.27's PNG decoder, which Loom used before, grew its buffer to
/// a chunk's declared length before finding the data missing and copied from a null
/// pointer on an empty first IDAT chunk (both found by fuzz/fuzz_png_jpeg). A file cut
/// short, a bad CRC on a critical chunk or a missing IEND is an error. Throws
/// Error("corrupt or truncated PNG file (<libpng's reason>)", \p where).
PngSamples decode_png(std::string_view bytes, const std::string& where,
                      const std::function<void(int width, int height)>& check_size);

}  // namespace loom::io::detail
