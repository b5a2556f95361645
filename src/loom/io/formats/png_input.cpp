#include <algorithm>
#include <bit>
#include <cstring>
#include <vector>

#include <fmt/format.h>
#include <png.h>

#include <loom/core/error.h>
#include <loom/io/formats/error_jump.h>
#include <loom/io/formats/png_input.h>

namespace loom::io::detail {

namespace {

/// The bytes libpng reads from, and where its errors jump back to.
struct PngSource {
    std::string_view bytes;
    std::size_t next = 0;
    ErrorJump jump;
};

[[noreturn]] void on_error(png_structp png, png_const_charp message) {
    jump_back(static_cast<PngSource*>(png_get_error_ptr(png))->jump, message);
}

/// Warnings (an ancillary chunk with a bad CRC or an odd colour profile, which libpng
/// skips) do not stop the read.
void on_warning(png_structp, png_const_charp) {}

void on_read(png_structp png, png_bytep data, png_size_t length) {
    PngSource& source = *static_cast<PngSource*>(png_get_io_ptr(png));
    if (length > source.bytes.size() - source.next)
        on_error(png, "the file ends inside a chunk");
    std::memcpy(data, source.bytes.data() + source.next, length);
    source.next += length;
}

/// libpng's read and info structures, destroyed together.
struct PngReader {
    png_structp png = nullptr;
    png_infop info = nullptr;
    PngReader(const PngReader&) = delete;
    PngReader& operator=(const PngReader&) = delete;
    explicit PngReader(PngSource& source)
        : png(png_create_read_struct(PNG_LIBPNG_VER_STRING, &source, on_error,
                                     on_warning)) {
        if (png) info = png_create_info_struct(png);
    }
    ~PngReader() { png_destroy_read_struct(&png, &info, nullptr); }
};

}  // namespace

PngSamples decode_png(std::string_view bytes, const std::string& where,
                      const std::function<void(int width, int height)>& check_size) {
    PngSource source{bytes, 0, {}};
    PngReader reader(source);
    if (!reader.png || !reader.info) throw Error("PNG decoder: out of memory", where);
    png_structp png = reader.png;
    png_infop info = reader.info;
    png_set_read_fn(png, &source, on_read);
    const auto fail = [&] {
        return Error(
            fmt::format("corrupt or truncated PNG file ({})", source.jump.message),
            where);
    };

    png_uint_32 width = 0, height = 0;
    int depth = 0;
    if (!guarded(source.jump, [&] {
            png_read_info(png, info);
            width = png_get_image_width(png, info);
            height = png_get_image_height(png, info);
            depth = png_get_bit_depth(png, info);
        }))
        throw fail();
    check_size(int(std::min<png_uint_32>(width, 1u << 30)),
               int(std::min<png_uint_32>(height, 1u << 30)));

    PngSamples out;
    out.width = int(width);
    out.height = int(height);
    const std::size_t samples = std::size_t(width) * std::size_t(height) * 3;
    std::vector<png_bytep> rows(height);
    if (depth == 16) {
        out.rgb16.resize(samples);
        for (png_uint_32 y = 0; y < height; ++y)
            rows[y] = reinterpret_cast<png_bytep>(out.rgb16.data()
                                                  + std::size_t(y) * width * 3);
    } else {
        out.rgb8.resize(samples);
        for (png_uint_32 y = 0; y < height; ++y)
            rows[y] = out.rgb8.data() + std::size_t(y) * width * 3;
    }
    png_bytepp const row_pointers = rows.data();
    if (!guarded(source.jump, [&] {
            png_set_expand(png);  // palette to RGB, grey below 8 bits to 8, tRNS to alpha
            png_set_strip_alpha(png);
            png_set_gray_to_rgb(png);
            if (depth == 16 && std::endian::native == std::endian::little)
                png_set_swap(png);
            png_set_interlace_handling(png);
            png_read_update_info(png, info);
            if (png_get_rowbytes(png, info)
                != std::size_t(width) * 3 * (depth == 16 ? 2 : 1))
                on_error(png, "unexpected row size after the colour transforms");
            png_read_image(png, row_pointers);
            png_read_end(png, nullptr);
        }))
        throw fail();
    return out;
}

}  // namespace loom::io::detail
