#include <cstdio>  // jpeglib.h needs FILE and size_t declared before it
#include <memory>

#include <fmt/format.h>
#include <jpeglib.h>

#include <loom/core/error.h>
#include <loom/io/formats/error_jump.h>
#include <loom/io/formats/jpeg_input.h>

namespace loom::io::detail {

namespace {

/// libjpeg's error manager and where its errors jump back to.
struct JpegErrors {
    jpeg_error_mgr manager;  // first: libjpeg hands the callbacks a pointer to it
    ErrorJump jump;
};

[[noreturn]] void on_error(j_common_ptr info) {
    auto* errors = reinterpret_cast<JpegErrors*>(info->err);
    char message[JMSG_LENGTH_MAX];
    info->err->format_message(info, message);
    jump_back(errors->jump, message);
}

/// Warnings (level -1: corrupt data) are errors; trace messages are dropped.
void on_message(j_common_ptr info, int level) {
    if (level < 0) on_error(info);
}

struct DecompressDeleter {
    void operator()(jpeg_decompress_struct* d) const { jpeg_destroy_decompress(d); }
};

}  // namespace

JpegSamples decode_jpeg(std::string_view bytes, const std::string& where,
                        const std::function<void(int width, int height)>& check_size) {
    jpeg_decompress_struct info{};
    JpegErrors errors{};
    info.err = jpeg_std_error(&errors.manager);
    errors.manager.error_exit = on_error;
    errors.manager.emit_message = on_message;
    // Creating the decoder allocates, and an allocation that fails jumps back too.
    if (!guarded(errors.jump, [&] { jpeg_create_decompress(&info); }))
        throw Error(fmt::format("JPEG decoder: {}", errors.jump.message), where);
    const std::unique_ptr<jpeg_decompress_struct, DecompressDeleter> owner(&info);
    const auto fail = [&] {
        return Error(
            fmt::format("corrupt or truncated JPEG file ({})", errors.jump.message),
            where);
    };

    if (!guarded(errors.jump, [&] {
            jpeg_mem_src(&info, reinterpret_cast<const unsigned char*>(bytes.data()),
                         static_cast<unsigned long>(bytes.size()));
            jpeg_read_header(&info, TRUE);
        }))
        throw fail();
    check_size(int(info.image_width), int(info.image_height));
    if (!guarded(errors.jump, [&] {
            info.out_color_space = JCS_RGB;
            jpeg_start_decompress(&info);
        }))
        throw fail();
    JpegSamples out;
    out.width = int(info.output_width);
    out.height = int(info.output_height);
    const std::size_t row = std::size_t(out.width) * 3;
    out.rgb.resize(row * std::size_t(out.height));
    unsigned char* const first = out.rgb.data();
    if (!guarded(errors.jump, [&] {
            while (info.output_scanline < info.output_height) {
                JSAMPROW rows[1] = {first + row * info.output_scanline};
                jpeg_read_scanlines(&info, rows, 1);
            }
            jpeg_finish_decompress(&info);
        }))
        throw fail();
    return out;
}

}  // namespace loom::io::detail
