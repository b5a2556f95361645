// libFuzzer target: io::read_circles_file on a measured cross-section, with the
// enclosing radius found from the fibers and with a given one.

#include <loom/io/formats/circles_file.h>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace loom;
    const auto path = fuzz::write_input(data, size, "input.txt");
    fuzz::expect_errors([&] { (void)io::read_circles_file(path, std::nullopt); });
    return fuzz::expect_errors([&] { (void)io::read_circles_file(path, 1.0); });
}
