// stb_image_write (the PNG encoder) is compiled here only, with static linkage so that no
// other translation unit's copy can clash with it. PNG and JPEG are decoded by libpng and
// libjpeg-turbo (png_input, jpeg_input).
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#define STBI_WRITE_NO_STDIO
#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <new>
#include <string>
#include <string_view>
#include <system_error>

#include <Iex.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <fmt/format.h>
#include <stb_image_write.h>

#include <loom/core/atomic_file.h>
#include <loom/core/error.h>
#include <loom/io/formats/exr_input.h>
#include <loom/io/formats/image_file.h>
#include <loom/io/formats/jpeg_input.h>
#include <loom/io/formats/png_input.h>
#include <loom/io/formats/text_scan.h>

namespace loom::io {

namespace {

using Rgb = Spectrum<float, 3>;
static_assert(sizeof(Rgb) == 3 * sizeof(float),
              "EXR slices stride over packed RGB floats");

enum class Format { Exr, Png, Jpeg, Pfm };

Format format_of(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char ch) { return char(std::tolower(ch)); });
    if (ext == ".exr") return Format::Exr;
    if (ext == ".png") return Format::Png;
    if (ext == ".jpg" || ext == ".jpeg") return Format::Jpeg;
    if (ext == ".pfm") return Format::Pfm;
    throw Error(
        fmt::format("unsupported image format '{}' (expected .exr, .png, .jpg, .pfm)",
                    ext),
        path.string());
}

/// Throws unless a \p what of width x height is within the documented limits.
void check_size(const char* what, long long width, long long height,
                const std::string& where) {
    const bool ok = width >= 1 && height >= 1 && width <= k_max_image_side
                    && height <= k_max_image_side && width * height <= k_max_image_pixels;
    require(
        ok,
        fmt::format("{} size {} x {} is unsupported (expected 1 to {} pixels per side "
                    "and at most {} in all)",
                    what, width, height, k_max_image_side, k_max_image_pixels),
        where);
}

/// Throws unless a compressed file of \p file_bytes may hold the \p width x \p height
/// pixels its header declares: at most k_free_pixels, plus k_pixels_per_byte per byte
/// of the file (image_file.h). Checked before the decoder allocates the image.
void check_declared_size(const char* what, long long width, long long height,
                         std::size_t file_bytes, const std::string& where) {
    check_size(what, width, height, where);
    const long long most =
        k_free_pixels + k_pixels_per_byte * static_cast<long long>(file_bytes);
    require(width * height <= most,
            fmt::format("{} size {} x {} cannot be held by a file of {} bytes (at most "
                        "{} pixels): the file is corrupt or truncated",
                        what, width, height, file_bytes, most),
            where);
}

/// Runs \p body, turning the exceptions of OpenEXR and the allocator into an Error
/// that starts with \p action and names the file.
template <typename Body>
auto converting_errors(const char* action, const std::string& where, Body body) {
    try {
        return body();
    } catch (const Error&) {
        throw;
    } catch (const std::bad_alloc&) {
        throw Error(fmt::format("{}: out of memory", action), where);
    } catch (const std::exception& e) {
        std::string reason = e.what();
        std::replace(reason.begin(), reason.end(), '\n', ' ');
        throw Error(fmt::format("{}: {}", action, reason), where);
    }
}

std::string read_bytes(const std::filesystem::path& path, const std::string& where) {
    std::error_code ec;
    require(std::filesystem::is_regular_file(path, ec),
            "cannot open the image file (missing or not a regular file)", where);
    std::string bytes = detail::read_file(path);
    require(!bytes.empty(), "the image file is empty", where);
    return bytes;
}

// ---- OpenEXR ------------------------------------------------------------------------

/// An Imf::IStream over bytes already in memory.
class MemoryIStream final : public Imf::IStream {
public:
    MemoryIStream(const std::string& bytes, const std::string& name)
        : Imf::IStream(name.c_str()), m_bytes(bytes) {}

    bool read(char c[], int n) override {
        if (n < 0 || m_bytes.size() - m_pos < std::size_t(n))
            throw Iex::InputExc("file is truncated");
        std::memcpy(c, m_bytes.data() + m_pos, std::size_t(n));
        m_pos += std::size_t(n);
        return m_pos < m_bytes.size();
    }
    std::uint64_t tellg() override { return m_pos; }
    void seekg(std::uint64_t pos) override {
        m_pos = std::size_t(std::min<std::uint64_t>(pos, m_bytes.size()));
    }

private:
    const std::string& m_bytes;
    std::size_t m_pos = 0;
};

/// An Imf::OStream that collects the file in memory, for write_file_atomic.
class MemoryOStream final : public Imf::OStream {
public:
    explicit MemoryOStream(const std::string& name) : Imf::OStream(name.c_str()) {}

    void write(const char c[], int n) override {
        const std::size_t end = m_pos + std::size_t(n);
        if (m_bytes.size() < end) m_bytes.resize(end);
        std::memcpy(m_bytes.data() + m_pos, c, std::size_t(n));
        m_pos = end;
    }
    std::uint64_t tellp() override { return m_pos; }
    void seekp(std::uint64_t pos) override { m_pos = std::size_t(pos); }

    const std::string& bytes() const { return m_bytes; }

private:
    std::string m_bytes;
    std::size_t m_pos = 0;
};

long long side(int min, int max) {
    return static_cast<long long>(max) - min + 1;
}

/// The channels read into R, G, B: "R", "G", "B", or "Y" alone for a grey image.
std::vector<const char*> exr_channels(const Imf::ChannelList& channels,
                                      const std::string& where) {
    const bool rgb = channels.findChannel("R") && channels.findChannel("G")
                     && channels.findChannel("B");
    const bool grey = channels.findChannel("Y") && !channels.findChannel("RY")
                      && !channels.findChannel("BY");
    require(rgb || grey,
            "the EXR image has no R, G, B channels and no Y channel alone (luminance-"
            "chroma images are not supported)",
            where);
    std::vector<const char*> names =
        rgb ? std::vector<const char*>{"R", "G", "B"} : std::vector<const char*>{"Y"};
    for (const char* name : names) {
        const Imf::Channel& channel = *channels.findChannel(name);
        require(channel.xSampling == 1 && channel.ySampling == 1,
                fmt::format("EXR channel {} is subsampled, which is not supported", name),
                where);
    }
    return names;
}

render::Image read_exr(const std::string& bytes, const std::string& where) {
    detail::check_exr_input(bytes, where);  // what OpenEXR 3.1 allocates blindly
    MemoryIStream stream(bytes, where);
    Imf::InputFile file(stream);
    const Imath::Box2i display = file.header().displayWindow();
    const Imath::Box2i data = file.header().dataWindow();
    check_declared_size("image", side(display.min.x, display.max.x),
                        side(display.min.y, display.max.y), bytes.size(), where);
    check_declared_size("EXR data window", side(data.min.x, data.max.x),
                        side(data.min.y, data.max.y), bytes.size(), where);
    const std::vector<const char*> names = exr_channels(file.header().channels(), where);

    // Only the rows shared by the two windows are read; other pixels stay black.
    render::Image image(int(side(display.min.x, display.max.x)),
                        int(side(display.min.y, display.max.y)));
    const int y0 = std::max(data.min.y, display.min.y),
              y1 = std::min(data.max.y, display.max.y);
    const int x0 = std::max(data.min.x, display.min.x),
              x1 = std::min(data.max.x, display.max.x);
    if (y0 > y1 || x0 > x1) return image;

    // Read the data window's full width for those rows into packed RGB.
    const int data_width = int(side(data.min.x, data.max.x));
    std::vector<Rgb> rows(std::size_t(data_width) * std::size_t(y1 - y0 + 1));
    Imf::FrameBuffer frame;
    for (std::size_t c = 0; c < names.size(); ++c)
        frame.insert(names[c], Imf::Slice::Make(Imf::FLOAT, &rows[0].c[c],
                                                Imath::V2i(data.min.x, y0), data_width,
                                                y1 - y0 + 1, sizeof(Rgb),
                                                sizeof(Rgb) * std::size_t(data_width)));
    file.setFrameBuffer(frame);
    file.readPixels(y0, y1);

    // Copy the overlap into the display window; Y fills all three channels.
    for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
            Rgb v = rows[std::size_t(y - y0) * std::size_t(data_width)
                         + std::size_t(x - data.min.x)];
            if (names.size() == 1) v = Rgb(v.c[0]);
            image(x - display.min.x, y - display.min.y) = v;
        }
    return image;
}

std::string encode_exr(const render::Image& image, const std::string& where) {
    Imf::Header header(image.width, image.height);
    header.compression() = Imf::ZIP_COMPRESSION;
    Imf::FrameBuffer frame;
    const std::array<const char*, 3> names = {"R", "G", "B"};
    for (std::size_t c = 0; c < names.size(); ++c) {
        header.channels().insert(names[c], Imf::Channel(Imf::FLOAT));
        frame.insert(names[c],
                     Imf::Slice::Make(Imf::FLOAT, &image.pixels[0].c[c], Imath::V2i(0, 0),
                                      image.width, image.height, sizeof(Rgb),
                                      sizeof(Rgb) * std::size_t(image.width)));
    }
    MemoryOStream stream(where);
    {
        // The file is complete (line offsets written) once OutputFile is destroyed.
        Imf::OutputFile file(stream, header);
        file.setFrameBuffer(frame);
        file.writePixels(image.height);
    }
    return stream.bytes();
}

// ---- PNG (libpng) and JPEG (libjpeg-turbo) -------------------------------------------

/// An image from interleaved sRGB samples, three per pixel, each linearised by \p decode.
template <typename Sample, typename Decode>
render::Image image_from_samples(const Sample* samples, int width, int height,
                                 Decode decode) {
    render::Image image(width, height);
    for (std::size_t i = 0; i < image.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) image.pixels[i][c] = decode(samples[3 * i + c]);
    return image;
}

/// An image from 8-bit sRGB samples, three per pixel.
render::Image image_from_codes(const std::uint8_t* codes, int width, int height) {
    std::array<float, 256> table;
    for (std::size_t i = 0; i < table.size(); ++i)
        table[i] = srgb_to_linear(float(i) / 255.0f);
    return image_from_samples(codes, width, height,
                              [&table](std::uint8_t v) { return table[v]; });
}

/// A .png or .jpg file, decoded by what its bytes hold, as image viewers do (a JPEG
/// named .png is read); either decoder checks the header's size before it allocates.
render::Image read_png_or_jpeg(Format format, const std::string& bytes,
                               const std::string& where) {
    const auto check_size = [&](int width, int height) {
        check_declared_size("image", width, height, bytes.size(), where);
    };
    if (bytes.starts_with("\x89PNG\r\n\x1a\n")) {
        const detail::PngSamples png = detail::decode_png(bytes, where, check_size);
        if (png.rgb16.empty())
            return image_from_codes(png.rgb8.data(), png.width, png.height);
        return image_from_samples(
            png.rgb16.data(), png.width, png.height,
            [](std::uint16_t v) { return srgb_to_linear(float(v) / 65535.0f); });
    }
    if (bytes.starts_with("\xFF\xD8\xFF")) {
        const detail::JpegSamples jpeg = detail::decode_jpeg(bytes, where, check_size);
        return image_from_codes(jpeg.rgb.data(), jpeg.width, jpeg.height);
    }
    const char* kind = format == Format::Png ? "PNG" : "JPEG";
    throw Error(
        fmt::format("corrupt or truncated {} file (no PNG or JPEG signature)", kind),
        where);
}

void append_to_string(void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data),
                                               std::size_t(size));
}

/// The 8-bit sRGB code of a linear value; NaN and Inf give 0.
unsigned char srgb_code(float v) {
    if (!std::isfinite(v)) return 0;
    return static_cast<unsigned char>(
        std::lround(linear_to_srgb(std::clamp(v, 0.0f, 1.0f)) * 255.0f));
}

std::string encode_png(const render::Image& image, const std::string& where) {
    std::vector<unsigned char> codes(3 * image.pixels.size());
    for (std::size_t i = 0; i < codes.size(); ++i)
        codes[i] = srgb_code(image.pixels[i / 3][int(i % 3)]);
    std::string png;
    const int ok = stbi_write_png_to_func(append_to_string, &png, image.width,
                                          image.height, 3, codes.data(), 3 * image.width);
    require(ok != 0, "cannot encode the PNG image", where);
    return png;
}

// ---- PFM ------------------------------------------------------------------------------

bool is_space(char ch) {
    return std::isspace(static_cast<unsigned char>(ch)) != 0;
}

/// The next whitespace-separated token at or after \p pos, which is left just after it.
std::string_view next_token(const std::string& bytes, std::size_t& pos) {
    while (pos < bytes.size() && is_space(bytes[pos])) ++pos;
    const std::size_t begin = pos;
    while (pos < bytes.size() && !is_space(bytes[pos])) ++pos;
    return std::string_view(bytes).substr(begin, pos - begin);
}

template <typename T>
T parse_header_number(std::string_view token, const char* what,
                      const std::string& where) {
    T value{};
    const auto [end, ec] =
        std::from_chars(token.data(), token.data() + token.size(), value);
    require(ec == std::errc{} && end == token.data() + token.size() && !token.empty(),
            fmt::format("bad PFM header: expected the {}", what), where);
    return value;
}

float float_at(const char* p, bool little_endian) {
    std::uint32_t bits = 0;
    for (int i = 0; i < 4; ++i)
        bits |= std::uint32_t(static_cast<unsigned char>(p[little_endian ? i : 3 - i]))
                << (8 * i);
    return std::bit_cast<float>(bits);
}

render::Image read_pfm(const std::string& bytes, const std::string& where) {
    // Header: "PF" or "Pf", width, height, scale, then exactly one whitespace character.
    std::size_t pos = 0;
    const std::string_view magic = next_token(bytes, pos);
    require(magic == "PF" || magic == "Pf",
            "not a PFM file (expected 'PF' or 'Pf' first)", where);
    const int channels = magic == "PF" ? 3 : 1;
    const auto width =
        parse_header_number<long long>(next_token(bytes, pos), "width", where);
    const auto height =
        parse_header_number<long long>(next_token(bytes, pos), "height", where);
    const double scale =
        parse_header_number<double>(next_token(bytes, pos), "scale", where);
    require(std::isfinite(scale) && scale != 0,
            "bad PFM header: the scale must be finite and nonzero", where);
    check_size("image", width, height, where);

    // Pixel data, rows bottom first.
    const std::size_t begin = pos + 1;
    const std::size_t row_floats = std::size_t(width) * std::size_t(channels);
    const std::size_t expected = 4 * row_floats * std::size_t(height);
    const std::size_t found = begin <= bytes.size() ? bytes.size() - begin : 0;
    require(found >= expected,
            fmt::format("truncated PFM file: {} bytes of pixel data, expected {}", found,
                        expected),
            where);
    const bool little_endian = scale < 0;
    const float magnitude = float(std::abs(scale));
    render::Image image(static_cast<int>(width), static_cast<int>(height));
    for (int y = 0; y < image.height; ++y) {
        const char* row =
            bytes.data() + begin + 4 * row_floats * std::size_t(image.height - 1 - y);
        for (int x = 0; x < image.width; ++x)
            for (int c = 0; c < 3; ++c) {
                const std::size_t k = std::size_t(x * channels + (channels == 3 ? c : 0));
                const float v = float_at(row + 4 * k, little_endian);
                image(x, y)[c] = magnitude == 1 ? v : v * magnitude;
            }
    }
    return image;
}

void append_little_endian(std::string& out, float v) {
    const auto bits = std::bit_cast<std::uint32_t>(v);
    for (int i = 0; i < 4; ++i) out.push_back(char((bits >> (8 * i)) & 0xffu));
}

std::string encode_pfm(const render::Image& image) {
    std::string pfm = fmt::format("PF\n{} {}\n-1.0\n", image.width, image.height);
    pfm.reserve(pfm.size() + 12 * image.pixels.size());
    for (int y = image.height - 1; y >= 0; --y)
        for (int x = 0; x < image.width; ++x)
            for (int c = 0; c < 3; ++c) append_little_endian(pfm, image(x, y)[c]);
    return pfm;
}

// ---- dispatch -------------------------------------------------------------------------

render::Image decode(Format format, const std::string& bytes, const std::string& where) {
    if (format == Format::Exr) return read_exr(bytes, where);
    if (format == Format::Pfm) return read_pfm(bytes, where);
    return read_png_or_jpeg(format, bytes, where);
}

std::string encode(Format format, const render::Image& image, const std::string& where) {
    if (format == Format::Exr) return encode_exr(image, where);
    if (format == Format::Png) return encode_png(image, where);
    if (format == Format::Pfm) return encode_pfm(image);
    throw Error("cannot write JPEG images (expected .exr, .png or .pfm)", where);
}

}  // namespace

float srgb_to_linear(float s) {
    const double v = s;
    return float(v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4));
}

float linear_to_srgb(float v) {
    const double l = v;
    return float(l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1 / 2.4) - 0.055);
}

render::Image read_image(const std::filesystem::path& path, double exposure_stops) {
    const std::string where = path.string();
    require(std::isfinite(exposure_stops),
            "the exposure must be a finite number of stops", where);
    const Format format = format_of(path);
    render::Image image = converting_errors("cannot read the image", where, [&] {
        return decode(format, read_bytes(path, where), where);
    });
    if (exposure_stops != 0) {
        const auto gain = float(std::exp2(exposure_stops));
        for (Rgb& p : image.pixels) p *= gain;
    }
    return image;
}

std::string encode_image(const render::Image& image, const std::string& name) {
    const Format format = format_of(name);
    check_size("image", image.width, image.height, name);
    require(image.pixels.size() == std::size_t(image.width) * std::size_t(image.height),
            fmt::format("the {} x {} image holds {} pixels", image.width, image.height,
                        image.pixels.size()),
            name);
    return converting_errors("cannot write the image", name,
                             [&] { return encode(format, image, name); });
}

void write_image(const std::filesystem::path& path, const render::Image& image) {
    write_file_atomic(path, encode_image(image, path.string()));
}

}  // namespace loom::io
