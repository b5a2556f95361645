#include "fuzz_support.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <loom/io/formats/image_file.h>

namespace loom::fuzz {

namespace fs = std::filesystem;

namespace {

/// Removes the scratch directory; registered with atexit by scratch_dir().
void remove_scratch() {
    std::error_code ignored;
    fs::remove_all(scratch_dir(), ignored);
}

/// A small image with a gradient, so that masks and photos are not uniform.
render::Image small_image(int width, int height) {
    render::Image image(width, height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            image(x, y) = Spectrum<float, 3>(float(x) / float(width),
                                             float(y) / float(height), 0.5f);
    return image;
}

}  // namespace

const fs::path& scratch_dir() {
    static const fs::path dir = [] {
        fs::path d =
            fs::temp_directory_path() / ("loom-fuzz-" + std::to_string(getpid()));
        fs::create_directories(d);
        return d;
    }();
    static const bool registered = (std::atexit(remove_scratch), true);
    (void)registered;
    return dir;
}

void install_assets() {
    static const bool installed = [] {
        fs::copy(LOOM_FUZZ_ASSETS, scratch_dir(),
                 fs::copy_options::recursive | fs::copy_options::overwrite_existing);
        for (const char* name : {"front", "left", "right", "oblique", "backlit", "below",
                                 "side-oblique", "back-oblique", "photo"})
            io::write_image(scratch_dir() / (std::string(name) + ".exr"),
                            small_image(8, 6));
        io::write_image(scratch_dir() / "photo.pfm", small_image(8, 6));
        io::write_image(scratch_dir() / "photo.png", small_image(8, 6));
        io::write_image(scratch_dir() / "mask.png", small_image(8, 6));
        return true;
    }();
    (void)installed;
}

void note_error(const Error& e) {
    static const bool verbose = std::getenv("LOOM_FUZZ_VERBOSE") != nullptr;
    if (verbose) std::fprintf(stderr, "loom::Error: %s\n", e.what());
}

fs::path write_input(const std::uint8_t* data, std::size_t size, std::string_view name) {
    fs::path path = scratch_dir() / name;
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
    if (!out.flush()) {
        std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
        std::abort();
    }
    return path;
}

}  // namespace loom::fuzz

/// libFuzzer's start-up hook: the readers' warnings (hair strands dropped, WIF quirks)
/// would flood the output, so the log is off.
extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
    spdlog::set_level(spdlog::level::off);
    return 0;
}
