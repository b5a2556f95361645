// libFuzzer target: io::read_image on a PFM file.

#include <loom/io/formats/image_file.h>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto path = loom::fuzz::write_input(data, size, "input.pfm");
    return loom::fuzz::expect_errors([&] { (void)loom::io::read_image(path); });
}
