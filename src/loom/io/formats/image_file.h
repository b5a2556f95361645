#pragma once

#include <filesystem>

#include <loom/render/image.h>

namespace loom::io {

/// \brief The largest width or height, in pixels, that read_image and write_image accept.
inline constexpr int k_max_image_side = 65536;

/// \brief The largest pixel count (16384^2, 3 GiB of float RGB) that read_image and
/// write_image accept, so that a corrupt header cannot exhaust memory.
inline constexpr long long k_max_image_pixels = 1LL << 28;

/// \brief A compressed image file (EXR, PNG, JPEG) may declare at most k_free_pixels
/// plus k_pixels_per_byte pixels per byte of the file. Real files stay far below: zlib
/// expands a byte to at most about 1,032, a JPEG block of 64 pixels costs at least two
/// bits; a header that declares more is corrupt, and would make the decoder allocate
/// gigabytes for a file of a few hundred bytes. (A 16384^2 image needs 64 KiB.)
inline constexpr long long k_free_pixels = 1LL << 20;
inline constexpr long long k_pixels_per_byte = 4096;

/// \brief The exact sRGB electro-optical transfer function (IEC 61966-2-1): an encoded
/// value in [0, 1] to linear light, `s / 12.92` up to 0.04045 and
/// `((s + 0.055) / 1.055)^2.4` above. Values outside [0, 1] follow the same formula.
float srgb_to_linear(float s);

/// \brief The exact sRGB opto-electronic transfer function, the inverse of
/// srgb_to_linear: `12.92 v` up to 0.0031308 and `1.055 v^(1/2.4) - 0.055` above.
float linear_to_srgb(float v);

/// \brief Reads a linear-RGB image; the format follows the extension, in any case.
///
/// - `.exr`: OpenEXR, scan-line or tiled (the first part of a multi-part file). The R,
///   G and B channels (half, float or uint) are read; a file with only Y is grey. Alpha
///   and other channels are ignored. The image has the display window's size; pixels of
///   the display window outside the data window are black.
/// - `.png`, `.jpg`, `.jpeg`: 8- or 16-bit PNG and baseline/progressive JPEG, taken to
///   be sRGB-encoded (embedded gamma and ICC profiles are ignored) and decoded with
///   srgb_to_linear. Greyscale becomes grey RGB; alpha is ignored.
/// - `.pfm`: `PF` (RGB) or `Pf` (grey), rows bottom first; a negative scale means
///   little-endian floats, a positive one big-endian, and values are multiplied by
///   the scale's magnitude.
///
/// \param path           The file to read.
/// \param exposure_stops Linear values are multiplied by 2^exposure_stops (to bring a
///                       photograph to a renderer's scale); 0 leaves them as stored.
/// \return The image, top row first. Throws Error naming the file if it cannot be read,
///         has an unsupported extension, is corrupt or truncated, or is empty or exceeds
///         k_max_image_side or k_max_image_pixels, or is compressed and declares more
///         pixels than its size allows (k_pixels_per_byte).
render::Image read_image(const std::filesystem::path& path, double exposure_stops = 0);

/// \brief Writes \p image atomically (a temporary file beside \p path, then a rename);
/// the format follows the extension, in any case.
///
/// - `.exr`: 32-bit float R, G, B with ZIP compression; NaN and Inf are kept.
/// - `.png`: 8-bit sRGB: each value is clamped to [0, 1], encoded with linear_to_srgb
///   and rounded. NaN and Inf (of either sign) become 0.
/// - `.pfm`: `PF`, little-endian float RGB, bottom row first, bit-exact.
///
/// Throws Error naming the file for an unsupported extension (`.jpg` is read-only), an
/// empty or oversized image, or a failed write; the old file, if any, is then intact.
void write_image(const std::filesystem::path& path, const render::Image& image);

/// \brief The bytes write_image() would write to a file named \p name (its extension
/// chooses the format), for a network reply. Throws Error naming \p name as write_image.
std::string encode_image(const render::Image& image, const std::string& name);

}  // namespace loom::io
