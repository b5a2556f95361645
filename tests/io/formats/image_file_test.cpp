// read_image / write_image: bit-exact EXR and PFM round trips, PNG within 8-bit
// quantisation, the sRGB curve against reference values, EXR files written here with
// OpenEXR itself (half, uint, Y only, data window != display window), PNGs assembled by
// hand (greyscale, 16-bit), JPEGs from stb and from libjpeg (progressive, greyscale),
// exposure, and the errors for bad files.

#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>  // jpeglib.h needs FILE and size_t declared before it
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfRgbaFile.h>
#include <gtest/gtest.h>
#include <jpeglib.h>
#include <stb/stb_image_write.h>

#include <loom/core/error.h>
#include <loom/io/formats/image_file.h>

#include "support/temp_dir.h"

namespace loom::io {
namespace {

using test::TempDir;
using Rgb = Spectrum<float, 3>;
namespace fs = std::filesystem;

constexpr float Nan = std::numeric_limits<float>::quiet_NaN();
constexpr float Inf = std::numeric_limits<float>::infinity();

std::string file_bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The Error read_image throws for \p p (a failure if it throws none).
Error read_error(const fs::path& p) {
    try {
        read_image(p);
    } catch (const Error& e) {
        return e;
    }
    ADD_FAILURE() << "no error reading " << p;
    return Error("");
}

Error write_error(const fs::path& p, const render::Image& image) {
    try {
        write_image(p, image);
    } catch (const Error& e) {
        return e;
    }
    ADD_FAILURE() << "no error writing " << p;
    return Error("");
}

/// Expects read_image(p) to throw an Error naming \p p whose message contains \p text.
void expect_read_error(const fs::path& p, const std::string& text) {
    const Error e = read_error(p);
    EXPECT_EQ(e.where(), p.string());
    EXPECT_NE(e.message().find(text), std::string::npos) << e.message();
    EXPECT_EQ(e.message().find('\n'), std::string::npos) << e.message();
}

void expect_bits_equal(const render::Image& a, const render::Image& b) {
    ASSERT_EQ(a.width, b.width);
    ASSERT_EQ(a.height, b.height);
    for (std::size_t i = 0; i < a.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c)
            EXPECT_EQ(std::bit_cast<std::uint32_t>(a.pixels[i][c]),
                      std::bit_cast<std::uint32_t>(b.pixels[i][c]))
                << "pixel " << i << " channel " << c << ": " << a.pixels[i][c] << " vs "
                << b.pixels[i][c];
}

/// A 5 x 3 image of distinct values: HDR, tiny (normal and subnormal), negative, zero.
render::Image hdr_image() {
    render::Image image(5, 3);
    const std::vector<float> values = {0.0f, 1e4f,     1e-30f,   1e-40f, -2.5f,     0.18f,
                                       1.0f, 65504.0f, 3.14159f, 7e-8f,  123456.78f};
    for (std::size_t i = 0; i < image.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c)
            image.pixels[i][c] = values[(3 * i + std::size_t(c)) % values.size()]
                                 * (1.0f + float(i) / 64.0f);
    return image;
}

// ---- OpenEXR files written with the library itself -----------------------------------

template <typename T>
void write_exr(const fs::path& p, const Imath::Box2i& display, const Imath::Box2i& data,
               const std::vector<std::string>& names, Imf::PixelType type,
               const std::function<float(int, int, int)>& value) {
    Imf::Header header(display, data);
    const int w = data.max.x - data.min.x + 1, h = data.max.y - data.min.y + 1;
    const std::size_t plane = std::size_t(w) * std::size_t(h);
    std::vector<T> samples(names.size() * plane);
    Imf::FrameBuffer frame;
    for (std::size_t c = 0; c < names.size(); ++c) {
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                samples[c * plane + std::size_t(y * w + x)] =
                    T(value(data.min.x + x, data.min.y + y, int(c)));
        header.channels().insert(names[c], Imf::Channel(type));
        frame.insert(names[c], Imf::Slice::Make(type, &samples[c * plane], data,
                                                sizeof(T), sizeof(T) * std::size_t(w)));
    }
    Imf::OutputFile file(p.c_str(), header);
    file.setFrameBuffer(frame);
    file.writePixels(h);
}

Imath::Box2i box(int x0, int y0, int x1, int y1) {
    return Imath::Box2i(Imath::V2i(x0, y0), Imath::V2i(x1, y1));
}

// ---- PNG files assembled by hand (stored deflate, filter 0) ---------------------------

void put_be32(std::string& s, std::uint32_t v) {
    for (int shift = 24; shift >= 0; shift -= 8) s.push_back(char((v >> shift) & 0xffu));
}

std::uint32_t crc32(const std::string& bytes) {
    std::uint32_t crc = 0xffffffffu;
    for (unsigned char b : bytes) {
        crc ^= b;
        for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
    }
    return ~crc;
}

std::string png_chunk(const std::string& type, const std::string& data) {
    std::string chunk;
    put_be32(chunk, std::uint32_t(data.size()));
    chunk += type + data;
    put_be32(chunk, crc32(type + data));
    return chunk;
}

/// A zlib stream of \p raw in stored (uncompressed) deflate blocks.
std::string zlib_stored(const std::string& raw) {
    std::string z = "\x78\x01";
    std::size_t pos = 0;
    do {
        const std::size_t n = std::min<std::size_t>(raw.size() - pos, 65535);
        const bool last = pos + n == raw.size();
        z.push_back(last ? 1 : 0);
        for (std::uint32_t v : {std::uint32_t(n), std::uint32_t(n) ^ 0xffffu}) {
            z.push_back(char(v & 0xffu));
            z.push_back(char((v >> 8) & 0xffu));
        }
        z += raw.substr(pos, n);
        pos += n;
    } while (pos < raw.size());
    std::uint32_t a = 1, b = 0;
    for (unsigned char ch : raw) {
        a = (a + ch) % 65521;
        b = (b + a) % 65521;
    }
    put_be32(z, (b << 16) | a);
    return z;
}

/// A PNG of \p rows (samples of one row each, big-endian for 16 bits) with the given
/// bit depth and colour type (0 grey, 2 RGB).
std::string png_file(int width, const std::vector<std::string>& rows, int bit_depth,
                     int colour_type) {
    std::string ihdr;
    put_be32(ihdr, std::uint32_t(width));
    put_be32(ihdr, std::uint32_t(rows.size()));
    ihdr += {char(bit_depth), char(colour_type), 0, 0, 0};
    std::string raw;
    for (const std::string& row : rows) raw += '\0' + row;
    return std::string("\x89PNG\r\n\x1a\n", 8) + png_chunk("IHDR", ihdr)
           + png_chunk("IDAT", zlib_stored(raw)) + png_chunk("IEND", "");
}

// ---- the sRGB curve
// --------------------------------------------------------------------

TEST(ImageFile, SrgbCurveMatchesReferenceValues) {
    // IEC 61966-2-1, evaluated independently in double precision.
    EXPECT_NEAR(linear_to_srgb(0.5f), 0.7353570f, 1e-6f);
    EXPECT_NEAR(linear_to_srgb(0.18f), 0.4613561f, 1e-6f);
    EXPECT_NEAR(linear_to_srgb(0.01f), 0.0998528f, 1e-6f);
    EXPECT_NEAR(linear_to_srgb(0.001f), 0.01292f, 1e-7f);  // the linear toe
    EXPECT_NEAR(linear_to_srgb(1.0f), 1.0f, 1e-6f);
    EXPECT_EQ(linear_to_srgb(0.0f), 0.0f);
    EXPECT_NEAR(srgb_to_linear(0.5f), 0.2140411f, 1e-6f);
    EXPECT_NEAR(srgb_to_linear(0.2f), 0.0331048f, 1e-6f);
    EXPECT_NEAR(srgb_to_linear(128.0f / 255.0f), 0.2158605f, 1e-6f);
    EXPECT_NEAR(srgb_to_linear(0.0403f), 0.0403f / 12.92f, 1e-9f);  // just below the knee
    EXPECT_NEAR(linear_to_srgb(0.003f), 0.003f * 12.92f, 1e-8f);
    EXPECT_NEAR(srgb_to_linear(1.0f), 1.0f, 1e-6f);
    EXPECT_EQ(srgb_to_linear(0.0f), 0.0f);
}

TEST(ImageFile, SrgbCurveIsContinuousAtTheBreakpoints) {
    const float below = std::nextafter(0.0031308f, 0.0f);
    const float above = std::nextafter(0.0031308f, 1.0f);
    EXPECT_NEAR(linear_to_srgb(below), 0.04045f, 1e-6f);
    EXPECT_NEAR(linear_to_srgb(above), 0.04045f, 1e-6f);
    EXPECT_NEAR(srgb_to_linear(std::nextafter(0.04045f, 0.0f)), 0.0031308f, 2e-8f);
    EXPECT_NEAR(srgb_to_linear(std::nextafter(0.04045f, 1.0f)), 0.0031308f, 2e-8f);
}

TEST(ImageFile, SrgbRoundTripIsMonotoneAndInverse) {
    float previous = -1;
    for (int i = 0; i <= 4096; ++i) {
        const float v = float(i) / 4096.0f;
        const float back = srgb_to_linear(linear_to_srgb(v));
        EXPECT_NEAR(back, v, 1e-6f + 2e-6f * v);
        EXPECT_GE(back, previous) << v;
        previous = back;
    }
}

// ---- round trips ---------------------------------------------------------------------

TEST(ImageFile, ExrRoundTripIsBitExactFloatWithZip) {
    TempDir dir("image_exr");
    render::Image image = hdr_image();
    image(4, 2) = Rgb(Nan, Inf, -Inf);
    const fs::path p = dir.path() / "hdr.exr";
    write_image(p, image);
    expect_bits_equal(read_image(p), image);

    Imf::InputFile file(p.c_str());
    EXPECT_EQ(file.header().compression(), Imf::ZIP_COMPRESSION);
    for (const char* name : {"R", "G", "B"}) {
        ASSERT_NE(file.header().channels().findChannel(name), nullptr) << name;
        EXPECT_EQ(file.header().channels().findChannel(name)->type, Imf::FLOAT) << name;
    }
}

TEST(ImageFile, ExtensionsAreCaseInsensitiveAndWritesLeaveNoTemporaries) {
    TempDir dir("image_case");
    const render::Image image = hdr_image();
    for (const char* name : {"a.EXR", "b.Pfm"}) {
        write_image(dir.path() / name, image);
        write_image(dir.path() / name, image);  // over an existing file
        expect_bits_equal(read_image(dir.path() / name), image);
    }
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir.path()))
        names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    EXPECT_EQ(names, (std::vector<std::string>{"a.EXR", "b.Pfm"}));
}

TEST(ImageFile, PfmRoundTripIsBitExactLittleEndianBottomRowFirst) {
    TempDir dir("image_pfm");
    render::Image image = hdr_image();
    image(1, 1) = Rgb(Nan, -Inf, -0.0f);
    const fs::path p = dir.path() / "hdr.pfm";
    write_image(p, image);
    expect_bits_equal(read_image(p), image);

    const std::string bytes = file_bytes(p);
    const std::string header = "PF\n5 3\n-1.0\n";
    ASSERT_EQ(bytes.size(), header.size() + 5 * 3 * 12);
    EXPECT_EQ(bytes.substr(0, header.size()), header);
    // The first float stored is the red of the bottom-left pixel, least significant
    // first.
    const auto bits = std::bit_cast<std::uint32_t>(image(0, 2)[0]);
    for (int i = 0; i < 4; ++i)
        EXPECT_EQ(static_cast<unsigned char>(bytes[header.size() + std::size_t(i)]),
                  (bits >> (8 * i)) & 0xffu);
}

TEST(ImageFile, PfmReadsBigEndianGreyWithScale) {
    TempDir dir("image_pfm_be");
    // Pf (grey), 1 x 2, positive scale 2: big-endian, values doubled; bottom row first.
    std::string bytes = "Pf\n1 2\n2.0\n";
    for (float v : {0.25f, 3.0f}) put_be32(bytes, std::bit_cast<std::uint32_t>(v));
    const render::Image image = read_image(dir.write("grey.pfm", bytes));
    ASSERT_EQ(image.width, 1);
    ASSERT_EQ(image.height, 2);
    EXPECT_EQ(image(0, 0), Rgb(6.0f));  // top row: the second row stored
    EXPECT_EQ(image(0, 1), Rgb(0.5f));
}

// A hand-made 2 x 2 RGB file, floats 1..12 in file order, in both byte orders (the sign
// of the scale), scale magnitude 0.5: the first row stored is the image's bottom one,
// pixels left to right, channels r g b, every value halved.
TEST(ImageFile, PfmScaleSignIsTheByteOrderAndItsMagnitudeScales) {
    TempDir dir("image_pfm_order");
    for (const bool little : {true, false}) {
        std::string bytes = little ? "PF\n2 2\n-0.5\n" : "PF\n2 2\n0.5\n";
        for (int k = 1; k <= 12; ++k) {
            const auto bits = std::bit_cast<std::uint32_t>(float(k));
            if (little)
                for (int i = 0; i < 4; ++i)
                    bytes.push_back(char((bits >> (8 * i)) & 0xffu));
            else
                put_be32(bytes, bits);
        }
        const render::Image image =
            read_image(dir.write(little ? "le.pfm" : "be.pfm", bytes));
        ASSERT_EQ(image.width, 2);
        ASSERT_EQ(image.height, 2);
        EXPECT_EQ(image(0, 1), Rgb(0.5f, 1.0f, 1.5f)) << little;  // bottom left
        EXPECT_EQ(image(1, 1), Rgb(2.0f, 2.5f, 3.0f)) << little;
        EXPECT_EQ(image(0, 0), Rgb(3.5f, 4.0f, 4.5f)) << little;  // top left
        EXPECT_EQ(image(1, 0), Rgb(5.0f, 5.5f, 6.0f)) << little;
    }
}

TEST(ImageFile, PngRoundTripIsWithinEightBitQuantisation) {
    TempDir dir("image_png");
    render::Image image(64, 3);
    for (int x = 0; x < 64; ++x)
        for (int y = 0; y < 3; ++y)
            image(x, y) =
                Rgb(float(x) / 63.0f, std::pow(float(x) / 63.0f, 3.0f) * float(y),
                    1.2f * float(x) / 63.0f - 0.1f);
    const fs::path p = dir.path() / "ramp.png";
    write_image(p, image);
    const render::Image back = read_image(p);
    ASSERT_EQ(back.width, 64);
    ASSERT_EQ(back.height, 3);
    for (std::size_t i = 0; i < image.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            const float expected =
                linear_to_srgb(std::clamp(image.pixels[i][c], 0.f, 1.f));
            EXPECT_NEAR(linear_to_srgb(back.pixels[i][c]), expected, 0.5f / 255 + 1e-5f)
                << "pixel " << i << " channel " << c;
        }

    // 8-bit RGB, as the PNG's header says.
    const std::string bytes = file_bytes(p);
    ASSERT_GT(bytes.size(), 26u);
    EXPECT_EQ(bytes[24], 8);  // bit depth
    EXPECT_EQ(bytes[25], 2);  // colour type RGB
}

TEST(ImageFile, PngRampThroughEightBitsStaysMonotone) {
    TempDir dir("image_png_ramp");
    render::Image ramp(1000, 1);
    for (int x = 0; x < 1000; ++x) ramp(x, 0) = Rgb(float(x) / 999.0f);
    write_image(dir.path() / "ramp.png", ramp);
    const render::Image back = read_image(dir.path() / "ramp.png");
    ASSERT_EQ(back.width, 1000);
    for (int x = 1; x < 1000; ++x) EXPECT_GE(back(x, 0)[0], back(x - 1, 0)[0]) << x;
    EXPECT_EQ(back(0, 0)[0], 0.0f);
    EXPECT_NEAR(back(999, 0)[0], 1.0f, 1e-6f);
}

TEST(ImageFile, PngClampsAndZeroesNonFiniteValues) {
    TempDir dir("image_png_clamp");
    render::Image image(5, 1);
    image(0, 0) = Rgb(2.0f, -1.0f, 0.5f);
    image(1, 0) = Rgb(Nan, Inf, -Inf);
    write_image(dir.path() / "c.png", image);
    const render::Image back = read_image(dir.path() / "c.png");
    EXPECT_NEAR(back(0, 0)[0], 1.0f, 1e-6f);
    EXPECT_EQ(back(0, 0)[1], 0.0f);
    EXPECT_NEAR(back(0, 0)[2], srgb_to_linear(188.0f / 255.0f),
                1e-6f);  // round(187.5...)
    EXPECT_EQ(back(1, 0), Rgb(0.0f));
}

// ---- files from other writers --------------------------------------------------------

TEST(ImageFile, ReadsHalfExrFromRgbaOutputFile) {
    TempDir dir("image_half");
    const fs::path p = dir.path() / "half.exr";
    const std::vector<Imf::Rgba> pixels = {
        Imf::Rgba(half(0.5f), half(0.25f), half(2.0f), half(0.3f)),
        Imf::Rgba(half(1024.0f), half(0.125f), half(0.0f), half(1.0f)),
        Imf::Rgba(half(6e-5f), half(-3.0f), half(65504.0f), half(0.0f))};
    {
        Imf::RgbaOutputFile file(p.c_str(), 3, 1, Imf::WRITE_RGBA);
        file.setFrameBuffer(pixels.data(), 1, 3);
        file.writePixels(1);
    }
    const render::Image image = read_image(p);
    ASSERT_EQ(image.width, 3);
    ASSERT_EQ(image.height, 1);
    for (int x = 0; x < 3; ++x) {
        const Imf::Rgba& px = pixels[std::size_t(x)];
        EXPECT_EQ(image(x, 0), Rgb(float(px.r), float(px.g), float(px.b))) << x;
    }
    EXPECT_EQ(image(0, 0), Rgb(0.5f, 0.25f, 2.0f));
}

TEST(ImageFile, ReadsUintAndGreyExrChannels) {
    TempDir dir("image_uint");
    const Imath::Box2i window = box(0, 0, 3, 1);
    write_exr<std::uint32_t>(
        dir.path() / "u.exr", window, window, {"B", "G", "R"}, Imf::UINT,
        [](int x, int y, int c) { return float(100 * c + 10 * y + x); });
    const render::Image u = read_image(dir.path() / "u.exr");
    EXPECT_EQ(u(3, 1), Rgb(213.0f, 113.0f, 13.0f));  // channels matched by name

    write_exr<float>(
        dir.path() / "y.exr", window, window, {"Y", "A"}, Imf::FLOAT,
        [](int x, int y, int c) { return c == 0 ? 0.5f * float(x + 4 * y) : 1; });
    const render::Image grey = read_image(dir.path() / "y.exr");
    EXPECT_EQ(grey(2, 1), Rgb(3.0f));
    EXPECT_EQ(grey(1, 0), Rgb(0.5f));
}

float exr_value(int x, int y, int c) {
    return float(1 + x) + 0.25f * float(y) + 8.0f * c;
}

TEST(ImageFile, ExrDataWindowInsideTheDisplayWindowIsBlackAround) {
    TempDir dir("image_window");
    const fs::path p = dir.path() / "w.exr";
    // Display window 6 x 4 with its origin at (-2, 10); data window 2 x 2 inside it.
    write_exr<half>(p, box(-2, 10, 3, 13), box(0, 11, 1, 12), {"R", "G", "B"}, Imf::HALF,
                    exr_value);
    const render::Image image = read_image(p);
    ASSERT_EQ(image.width, 6);
    ASSERT_EQ(image.height, 4);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 6; ++x) {
            const int wx = x - 2, wy = y + 10;  // window coordinates
            const bool inside = wx >= 0 && wx <= 1 && wy >= 11 && wy <= 12;
            const Rgb expected = inside ? Rgb(exr_value(wx, wy, 0), exr_value(wx, wy, 1),
                                              exr_value(wx, wy, 2))
                                        : Rgb(0.0f);
            EXPECT_EQ(image(x, y), expected) << x << ", " << y;
        }
}

TEST(ImageFile, ExrDataWindowBeyondTheDisplayWindowIsCropped) {
    TempDir dir("image_overscan");
    const fs::path p = dir.path() / "o.exr";
    write_exr<float>(p, box(0, 0, 3, 2), box(-2, 1, 5, 7), {"R", "G", "B"}, Imf::FLOAT,
                     exr_value);
    const render::Image image = read_image(p);
    ASSERT_EQ(image.width, 4);
    ASSERT_EQ(image.height, 3);
    EXPECT_EQ(image(0, 0), Rgb(0.0f));
    EXPECT_EQ(image(3, 0), Rgb(0.0f));
    EXPECT_EQ(image(0, 1),
              Rgb(exr_value(0, 1, 0), exr_value(0, 1, 1), exr_value(0, 1, 2)));
    EXPECT_EQ(image(3, 2),
              Rgb(exr_value(3, 2, 0), exr_value(3, 2, 1), exr_value(3, 2, 2)));
}

TEST(ImageFile, ReadsGreyscaleAndSixteenBitPngs) {
    TempDir dir("image_png_kinds");
    const fs::path grey = dir.write(
        "grey.png",
        png_file(3, {std::string("\x00\x80\xff", 3), std::string("\x40\x40\x40", 3)}, 8,
                 0));
    const render::Image g = read_image(grey);
    ASSERT_EQ(g.width, 3);
    ASSERT_EQ(g.height, 2);
    EXPECT_EQ(g(0, 0), Rgb(0.0f));
    EXPECT_EQ(g(1, 0), Rgb(srgb_to_linear(128.0f / 255.0f)));
    EXPECT_EQ(g(2, 0), Rgb(1.0f));
    EXPECT_EQ(g(1, 1), Rgb(srgb_to_linear(64.0f / 255.0f)));

    // 16-bit RGB: 0xffff, 0x0000, 0x8000 -> decoded at full precision, not 8 bits.
    const fs::path deep = dir.write(
        "deep.png", png_file(1, {std::string("\xff\xff\x00\x00\x80\x00", 6)}, 16, 2));
    const render::Image d = read_image(deep);
    EXPECT_NEAR(d(0, 0)[0], 1.0f, 1e-6f);
    EXPECT_EQ(d(0, 0)[1], 0.0f);
    EXPECT_NEAR(d(0, 0)[2], srgb_to_linear(32768.0f / 65535.0f), 1e-7f);
    EXPECT_NE(d(0, 0)[2], srgb_to_linear(128.0f / 255.0f));
}

void append_to(void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data),
                                               std::size_t(size));
}

/// A 16 x 16 JPEG of the sRGB codes (200, 100, 50), from stb_image_write.
std::string jpeg_file() {
    std::vector<unsigned char> codes(16 * 16 * 3);
    for (std::size_t i = 0; i < codes.size(); i += 3) {
        codes[i] = 200;
        codes[i + 1] = 100;
        codes[i + 2] = 50;
    }
    std::string jpeg;
    EXPECT_NE(stbi_write_jpg_to_func(append_to, &jpeg, 16, 16, 3, codes.data(), 100), 0);
    return jpeg;
}

TEST(ImageFile, ReadsJpeg) {
    TempDir dir("image_jpeg");
    const render::Image image = read_image(dir.write("c.JPEG", jpeg_file()));
    ASSERT_EQ(image.width, 16);
    ASSERT_EQ(image.height, 16);
    const Rgb px = image(7, 9);
    EXPECT_NEAR(linear_to_srgb(px[0]) * 255, 200, 2.0);
    EXPECT_NEAR(linear_to_srgb(px[1]) * 255, 100, 2.0);
    EXPECT_NEAR(linear_to_srgb(px[2]) * 255, 50, 2.0);
}

/// A JPEG of \p width x \p height pixels of \p components (1: grey, 3: RGB) samples
/// each, the sample of pixel (x, y) and component c \p sample(x, y, c), written by
/// libjpeg (quality 95), progressive or baseline.
std::string libjpeg_file(int width, int height, int components, bool progressive,
                         const std::function<unsigned char(int, int, int)>& sample) {
    jpeg_compress_struct info{};
    jpeg_error_mgr errors{};
    info.err = jpeg_std_error(&errors);
    jpeg_create_compress(&info);
    unsigned char* buffer = nullptr;
    unsigned long size = 0;
    jpeg_mem_dest(&info, &buffer, &size);
    info.image_width = JDIMENSION(width);
    info.image_height = JDIMENSION(height);
    info.input_components = components;
    info.in_color_space = components == 1 ? JCS_GRAYSCALE : JCS_RGB;
    jpeg_set_defaults(&info);
    jpeg_set_quality(&info, 95, TRUE);
    if (progressive) jpeg_simple_progression(&info);
    jpeg_start_compress(&info, TRUE);
    std::vector<unsigned char> row(std::size_t(width * components));
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x)
            for (int c = 0; c < components; ++c)
                row[std::size_t(x * components + c)] = sample(x, y, c);
        JSAMPROW rows[1] = {row.data()};
        jpeg_write_scanlines(&info, rows, 1);
    }
    jpeg_finish_compress(&info);
    jpeg_destroy_compress(&info);
    std::string file(reinterpret_cast<const char*>(buffer), size);
    std::free(buffer);
    return file;
}

// libjpeg-turbo decodes JPEG: progressive files and greyscale ones too, each sample
// within the codec's loss of its 8-bit sRGB code (a smooth image at quality 95).
TEST(ImageFile, ReadsProgressiveAndGreyscaleJpegs) {
    TempDir dir("image_jpeg_progressive");
    const auto code = [](int x, int y, int c) {
        return (unsigned char)(20 + 4 * x + 3 * y + 30 * c);  // at most 217
    };
    for (const int components : {1, 3})
        for (const bool progressive : {false, true}) {
            SCOPED_TRACE(components);
            SCOPED_TRACE(progressive);
            const std::string jpeg = libjpeg_file(24, 16, components, progressive, code);
            EXPECT_EQ(jpeg.find("\xFF\xC2") != std::string::npos, progressive);  // SOF2
            const render::Image image = read_image(dir.write("p.jpg", jpeg));
            ASSERT_EQ(image.width, 24);
            ASSERT_EQ(image.height, 16);
            double worst = 0;
            for (int y = 0; y < 16; ++y)
                for (int x = 0; x < 24; ++x)
                    for (int c = 0; c < 3; ++c) {
                        const double want = code(x, y, components == 1 ? 0 : c);
                        worst = std::max(
                            worst, std::abs(linear_to_srgb(image(x, y)[c]) * 255 - want));
                    }
            EXPECT_LT(worst, 4.0);
        }
    // Cut short, a progressive file is refused (libjpeg would fill the rest in grey).
    const std::string jpeg = libjpeg_file(24, 16, 3, true, code);
    expect_read_error(dir.write("cut.jpg", jpeg.substr(0, jpeg.size() * 2 / 3)),
                      "corrupt or truncated JPEG file (");
}

TEST(ImageFile, ExposureScalesLinearValues) {
    TempDir dir("image_exposure");
    render::Image image(1, 1);
    image(0, 0) = Rgb(0.25f, 1.0f, 3.0f);
    write_image(dir.path() / "e.pfm", image);
    EXPECT_EQ(read_image(dir.path() / "e.pfm", 2)(0, 0), Rgb(1.0f, 4.0f, 12.0f));
    EXPECT_EQ(read_image(dir.path() / "e.pfm", -1)(0, 0), Rgb(0.125f, 0.5f, 1.5f));

    // For sRGB files the gain applies after linearisation: code 255 is 1, then doubled.
    image(0, 0) = Rgb(1.0f, 0.5f, 0.0f);
    write_image(dir.path() / "e.png", image);
    const Rgb png = read_image(dir.path() / "e.png", 1)(0, 0);
    EXPECT_NEAR(png[0], 2.0f, 1e-6f);
    EXPECT_NEAR(png[1], 1.0f, 0.01f);
    EXPECT_EQ(png[2], 0.0f);
}

// ---- errors ---------------------------------------------------------------------------

TEST(ImageFile, UnknownExtensionsAndMissingFilesThrow) {
    TempDir dir("image_ext");
    const fs::path bmp = dir.write("x.bmp", "BM");
    expect_read_error(
        bmp, "unsupported image format '.bmp' (expected .exr, .png, .jpg, .pfm)");
    expect_read_error(dir.write("noext", "PF"), "unsupported image format ''");
    expect_read_error(dir.path() / "missing.exr", "cannot open");
    expect_read_error(dir.write("empty.png", ""), "empty");
    fs::create_directory(dir.path() / "folder.png");
    expect_read_error(dir.path() / "folder.png", "not a regular file");

    const render::Image image = hdr_image();
    EXPECT_NE(write_error(dir.path() / "y.tiff", image).message().find("'.tiff'"),
              std::string::npos);
    EXPECT_NE(write_error(dir.path() / "y.jpg", image).message().find("JPEG"),
              std::string::npos);
    EXPECT_FALSE(fs::exists(dir.path() / "y.jpg"));
    const Error io = write_error(dir.path() / "no" / "dir" / "z.exr", image);
    EXPECT_EQ(io.where(), (dir.path() / "no" / "dir" / "z.exr").string());
}

TEST(ImageFile, WritingAnEmptyOrInconsistentImageThrows) {
    TempDir dir("image_empty");
    EXPECT_NE(write_error(dir.path() / "e.exr", render::Image()).message().find("0 x 0"),
              std::string::npos);
    render::Image bad(2, 2);
    bad.pixels.pop_back();
    EXPECT_NE(write_error(dir.path() / "b.png", bad).message().find("3 pixels"),
              std::string::npos);
    EXPECT_FALSE(fs::exists(dir.path() / "e.exr"));
    EXPECT_FALSE(fs::exists(dir.path() / "b.png"));
}

TEST(ImageFile, TruncatedAndGarbageExrThrows) {
    TempDir dir("image_bad_exr");
    write_image(dir.path() / "good.exr", hdr_image());
    const std::string good = file_bytes(dir.path() / "good.exr");
    for (std::size_t keep :
         {std::size_t(3), std::size_t(40), good.size() / 2, good.size() - 5})
        expect_read_error(
            dir.write("cut" + std::to_string(keep) + ".exr", good.substr(0, keep)),
            "cannot read the image");
    expect_read_error(dir.write("garbage.exr", "this is not an OpenEXR file at all"),
                      "cannot read the image");
    std::string scrambled = good;
    for (std::size_t i = good.size() / 2; i < good.size(); ++i)
        scrambled[i] = char(i * 37);
    expect_read_error(dir.write("scrambled.exr", scrambled), "cannot read the image");
}

TEST(ImageFile, ExrWithAbsurdOrMissingChannelsThrows) {
    TempDir dir("image_absurd_exr");
    const fs::path wide = dir.path() / "wide.exr";
    write_exr<half>(wide, box(0, 0, 69999, 0), box(0, 0, 0, 0), {"R", "G", "B"},
                    Imf::HALF, exr_value);
    expect_read_error(wide, "image size 70000 x 1 is unsupported");
    const fs::path alpha = dir.path() / "alpha.exr";
    write_exr<half>(alpha, box(0, 0, 1, 1), box(0, 0, 1, 1), {"A", "Z"}, Imf::HALF,
                    exr_value);
    expect_read_error(alpha, "no R, G, B channels");
}

TEST(ImageFile, TruncatedAndGarbagePngAndJpegThrow) {
    TempDir dir("image_bad_png");
    write_image(dir.path() / "good.png", hdr_image());
    const std::string good = file_bytes(dir.path() / "good.png");
    for (std::size_t keep : {std::size_t(5), std::size_t(30), good.size() - 20})
        expect_read_error(
            dir.write("cut" + std::to_string(keep) + ".png", good.substr(0, keep)),
            "corrupt or truncated PNG");
    expect_read_error(dir.write("garbage.png", "not a png"), "corrupt or truncated PNG");
    expect_read_error(dir.write("garbage.jpg", std::string("\xff\xd8\xff\xe0junk", 8)),
                      "corrupt or truncated JPEG");
    const std::string jpeg = jpeg_file();
    expect_read_error(dir.write("cut.jpg", jpeg.substr(0, jpeg.size() / 2)),
                      "corrupt or truncated JPEG");
    expect_read_error(
        dir.write("wide.png", png_file(70000, {std::string(70000, '\x10')}, 8, 0)),
        "image size 70000 x 1 is unsupported");
}

// A header may declare a size only a file of its bytes could hold (k_pixels_per_byte):
// a few hundred bytes that declare 16384^2 pixels would have the decoders allocate 3 GiB.
TEST(ImageFile, CompressedFilesCannotDeclareMorePixelsThanTheirBytesHold) {
    TempDir dir("image_declared");
    const fs::path exr = dir.path() / "display.exr";
    write_exr<half>(exr, box(0, 0, 16383, 16383), box(0, 0, 0, 0), {"R", "G", "B"},
                    Imf::HALF, exr_value);
    expect_read_error(exr, "image size 16384 x 16384 cannot be held by a file of");
    std::string ihdr;  // 16384 x 16384 grey, 8 bits, over one row of data
    put_be32(ihdr, 16384);
    put_be32(ihdr, 16384);
    ihdr += {char(8), 0, 0, 0, 0};
    const std::string png =
        std::string("\x89PNG\r\n\x1a\n", 8) + png_chunk("IHDR", ihdr)
        + png_chunk("IDAT", zlib_stored('\0' + std::string(16, '\x10')))
        + png_chunk("IEND", "");
    expect_read_error(dir.write("declared.png", png),
                      "image size 16384 x 16384 cannot be held by a file of");
    // A real image well beyond k_free_pixels is still read: 2048^2 zero pixels
    // compress to about 12 KiB, which may hold 50 Mi pixels.
    write_image(dir.path() / "large.png", render::Image(2048, 2048));
    EXPECT_EQ(read_image(dir.path() / "large.png").width, 2048);
}

TEST(ImageFile, TruncatedAndMalformedPfmThrows) {
    TempDir dir("image_bad_pfm");
    expect_read_error(dir.write("cut.pfm", "PF\n2 2\n-1.0\n" + std::string(47, '\0')),
                      "truncated PFM file: 47 bytes of pixel data, expected 48");
    expect_read_error(dir.write("noeol.pfm", "PF\n1 1\n-1.0"), "truncated PFM");
    expect_read_error(dir.write("magic.pfm", "P6\n1 1\n255\n"), "not a PFM file");
    expect_read_error(dir.write("width.pfm", "PF\nabc 2\n-1.0\n"), "expected the width");
    expect_read_error(dir.write("height.pfm", "PF\n2\n"), "expected the height");
    expect_read_error(dir.write("scale.pfm", "PF\n1 1\n0\n" + std::string(12, '\0')),
                      "scale must be finite and nonzero");
    expect_read_error(dir.write("zero.pfm", "PF\n0 2\n-1.0\n"), "image size 0 x 2");
    expect_read_error(dir.write("huge.pfm", "Pf\n1 70000\n-1.0\n"), "65536");
}

}  // namespace
}  // namespace loom::io
