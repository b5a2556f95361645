#pragma once

// Internal to loom_io: JPEG decoding through libjpeg-turbo. Not part of the module's
// interface.

#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace loom::io::detail {

/// A decoded JPEG: 8-bit sRGB samples, three per pixel, row after row from the top.
struct JpegSamples {
    int width = 0, height = 0;
    std::vector<unsigned char> rgb;
};

/// \brief Decodes the JPEG file \p bytes (baseline or progressive; greyscale or YCbCr)
/// to RGB with libjpeg-turbo, calling \p check_size(width, height) with the header's
/// size before anything of that size is allocated (it throws to refuse it).
///
/// libjpeg-turbo is the decoder of record for untrusted JPEGs (it is fuzzed
/// continuously upstream); stb_image 2.27's JPEG decoder, which Loom used before, shifts
/// by negative amounts on corrupt entropy-coded data (found by fuzz/fuzz_png_jpeg). Its
/// warnings about corrupt data (a truncated file, a bad marker) count as errors: a
/// damaged photograph is refused, not decoded to grey.
/// Throws Error("corrupt or truncated JPEG file (<libjpeg's reason>)", \p where).
JpegSamples decode_jpeg(std::string_view bytes, const std::string& where,
                        const std::function<void(int width, int height)>& check_size);

}  // namespace loom::io::detail
