// libFuzzer target: io::read_image on PNG and JPEG files (the input read as `.png` and
// as `.jpg`; the seeds hold both kinds).

#include <loom/io/formats/image_file.h>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace loom;
    const auto png = fuzz::write_input(data, size, "input.png");
    fuzz::expect_errors([&] { (void)io::read_image(png); });
    const auto jpg = fuzz::write_input(data, size, "input.jpg");
    return fuzz::expect_errors([&] { (void)io::read_image(jpg); });
}
