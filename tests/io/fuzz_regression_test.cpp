// The inputs that a fuzz target of fuzz/ once failed on (a crash, a leak, a sanitizer
// report), kept in tests/io/fuzz_regressions/<target>/: each is fed to the reader its
// target calls, as the target does, and must now be read or rejected with a loom::Error
// whose message says why (docs/fuzzing.md).

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <zlib.h>

#include <loom/core/error.h>
#include <loom/io/formats/image_file.h>
#include <loom/io/formats/mesh_file.h>
#include <loom/io/formats/wif_file.h>
#include <loom/io/schemas/sim2d_json.h>
#include <loom/render/shape_data.h>

#include "support/temp_dir.h"

namespace loom::io {
namespace {

namespace fs = std::filesystem;

/// Reads the input at a path (with the extension its target gives it); throws what the
/// reader throws.
using Reader = std::function<void(const fs::path&)>;

struct TargetReader {
    std::string extension;
    Reader read;
};

/// The fuzz targets that have regression inputs, by directory name.
const std::map<std::string, TargetReader>& readers() {
    static const std::map<std::string, TargetReader> r = {
        // fuzz_png_jpeg reads its input as .png, then as .jpg: read_image decodes by
        // content.
        {"exr", {".exr", [](const fs::path& p) { (void)read_image(p); }}},
        {"ply", {".ply", [](const fs::path& p) { (void)read_mesh_file(p); }}},
        {"png_jpeg", {".jpg", [](const fs::path& p) { (void)read_image(p); }}},
        {"sim3d", {".sim3d.json", [](const fs::path& p) { (void)read_sim2d_file(p); }}},
        {"wif", {".wif", [](const fs::path& p) { (void)read_wif_file(p); }}},
    };
    return r;
}

std::string file_bytes(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

/// tests/io/fuzz_regressions/<target>/<file> for every file, sorted.
std::vector<fs::path> regression_inputs() {
    std::vector<fs::path> files;
    const fs::path root = fs::path(LOOM_SOURCE_DIR) / "tests/io/fuzz_regressions";
    for (const auto& dir : fs::directory_iterator(root))
        if (dir.is_directory())
            for (const auto& f : fs::directory_iterator(dir.path()))
                if (f.is_regular_file()) files.push_back(f.path());
    std::sort(files.begin(), files.end());
    return files;
}

TEST(FuzzRegressions, EveryInputReadsOrThrowsError) {
    test::TempDir dir("fuzz_regressions");
    const std::vector<fs::path> inputs = regression_inputs();
    ASSERT_FALSE(inputs.empty());
    for (const fs::path& input : inputs) {
        const std::string target = input.parent_path().filename().string();
        SCOPED_TRACE(input.string());
        const auto it = readers().find(target);
        ASSERT_NE(it, readers().end()) << "no reader for the fuzz target " << target;
        const fs::path copy =
            dir.write("input" + it->second.extension, file_bytes(input));
        try {
            it->second.read(copy);
        } catch (const Error& e) {
            EXPECT_FALSE(e.message().empty());
        }
    }
}

/// The message of the Error that read_image throws for \p input read as \p name ("" if
/// it reads).
std::string read_image_error(const fs::path& input, const std::string& name) {
    test::TempDir dir("fuzz_regression_image");
    const fs::path copy = dir.write(name, file_bytes(input));
    try {
        (void)read_image(copy);
    } catch (const Error& e) {
        EXPECT_EQ(e.where(), copy.string());
        return e.message();
    }
    return "";
}

const fs::path k_png_jpeg =
    fs::path(LOOM_SOURCE_DIR) / "tests/io/fuzz_regressions/png_jpeg";

// fuzz_png_jpeg's first find: a DHT segment listing 433 codes, which stb_image 2.27
// wrote past its 257 code lengths (UBSan: index 257 out of bounds). JPEG is now
// libjpeg-turbo's, which refuses the table.
TEST(FuzzRegressions, JpegHuffmanTableWithTooManyCodes) {
    for (const char* name : {"input.jpg", "input.png"})
        EXPECT_EQ(read_image_error(k_png_jpeg / "dht_433_codes.jpg", name),
                  "corrupt or truncated JPEG file (Bogus Huffman table definition)")
            << name;
}

// Its third: entropy-coded data that runs out of bits mid-code, after which stb_image
// 2.27 shifted by 24 minus a negative bit count (UBSan: shift exponent 35), the reason
// JPEG went to libjpeg-turbo; it stops at the stray bytes before the next marker.
TEST(FuzzRegressions, JpegEntropyDataThatRunsOutOfBits) {
    for (const char* name : {"input.jpg", "input.png"})
        EXPECT_EQ(
            read_image_error(k_png_jpeg / "code_bits_negative.jpg", name),
            "corrupt or truncated JPEG file (Corrupt JPEG data: 51 extraneous bytes "
            "before marker 0xc0)")
            << name;
}

// Its second: a 117-byte PNG whose second IDAT chunk declares 1.7 GB, for which stb
// grew its buffer to 2 GiB before it found the data missing. PNG is now libpng's, which
// checks each chunk's CRC (this file's first IDAT fails it) and reads the data as it
// comes; the same chunk after a header whose CRC is intact runs out of file.
TEST(FuzzRegressions, PngChunkLongerThanTheFile) {
    const std::string input = file_bytes(k_png_jpeg / "idat_length_past_end.png");
    test::TempDir dir("fuzz_regression_png");
    const auto error_of = [&](const std::string& bytes) {
        try {
            (void)read_image(dir.write("input.png", bytes));
        } catch (const Error& e) {
            return e.message();
        }
        return std::string();
    };
    EXPECT_EQ(error_of(input), "corrupt or truncated PNG file (IDAT: CRC error)");
    // A 1 x 1 grey PNG's signature and IHDR, then the same 1.7 GB IDAT.
    const std::string ihdr("IHDR\0\0\0\1\0\0\0\1\x08\0\0\0\0", 17);
    const auto be32 = [](unsigned long v) {
        return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
    };
    const std::string header =
        std::string("\x89PNG\r\n\x1a\n", 8) + be32(13) + ihdr
        + be32(crc32(0, reinterpret_cast<const Bytef*>(ihdr.data()), uInt(ihdr.size())));
    const std::string second_idat = input.substr(81);
    ASSERT_EQ(second_idat.substr(4, 4), "IDAT");
    EXPECT_EQ(error_of(header + second_idat),
              "corrupt or truncated PNG file (the file ends inside a chunk)");
}

// fuzz_exr's find: a header attribute that declares more bytes than the file holds, for
// which OpenEXR 3.1 allocated and cleared the declared size (4 s for 350 bytes under
// ASan).
TEST(FuzzRegressions, ExrAttributeLongerThanTheFile) {
    const fs::path input = fs::path(LOOM_SOURCE_DIR)
                           / "tests/io/fuzz_regressions/exr/attribute_size_past_end.exr";
    EXPECT_NE(read_image_error(input, "input.exr")
                  .find("cannot read the image: corrupt or truncated EXR file (attribute "
                        "at byte"),
              std::string::npos);
}

// fuzz_wif's find: a [TREADLING] key of 67 digits, cast from double to int (UBSan:
// outside the range of representable values).
TEST(FuzzRegressions, WifKeyTooLargeForAnInt) {
    test::TempDir dir("fuzz_regression_wif");
    const fs::path copy = dir.write(
        "input.wif", file_bytes(fs::path(LOOM_SOURCE_DIR)
                                / "tests/io/fuzz_regressions/wif/key_of_67_digits.wif"));
    try {
        (void)read_wif_file(copy);
        ADD_FAILURE() << "read " << copy;
    } catch (const Error& e) {
        EXPECT_NE(e.message().find("is not a thread number"), std::string::npos)
            << e.what();
        EXPECT_EQ(e.where(), copy.string() + ":25");
    }
}

// fuzz_ply's find (in a CI run): an element that declares no properties and a count of
// 0, whose size per instance (0 bytes) the count check divided by (UBSan: division by
// zero; SIGFPE in a release build). Such an element is allowed and holds nothing.
TEST(FuzzRegressions, PlyElementOfCountZeroWithoutProperties) {
    test::TempDir dir("fuzz_regression_ply");
    const fs::path copy = dir.write(
        "input.ply", file_bytes(fs::path(LOOM_SOURCE_DIR)
                                / "tests/io/fuzz_regressions/ply/"
                                  "element_without_properties_and_count_0.ply"));
    const render::TriangleMesh mesh = read_mesh_file(copy);
    EXPECT_EQ(mesh.positions.size(), 3u);
    EXPECT_EQ(mesh.triangles.size(), 1u);
}

// fuzz_sim3d's find: "bins" = 418446744073709551615, past the largest integer JSON
// holds exactly, reads as a double that no int holds (UBSan: the conversion is
// undefined); every integer field of Loom's JSON now checks its range (json_read.h).
TEST(FuzzRegressions, AnIntegerFieldBeyondItsTypesRange) {
    test::TempDir dir("fuzz_regression_sim3d");
    const fs::path copy =
        dir.write("input.sim3d.json",
                  file_bytes(fs::path(LOOM_SOURCE_DIR)
                             / "tests/io/fuzz_regressions/sim3d/bins_beyond_int.json"));
    try {
        (void)read_sim2d_file(copy);
        ADD_FAILURE() << "read";
    } catch (const Error& e) {
        EXPECT_EQ(e.message(),
                  "field 'bins' must be an integer in [-2147483648, 2147483647]");
    }
}

}  // namespace
}  // namespace loom::io
