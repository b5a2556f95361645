// libFuzzer target: io::read_hair_file on Cem Yuksel's binary .hair format, with the
// header's default thickness and with a given radius.

#include <loom/io/formats/curve_file.h>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace loom;
    const auto path = fuzz::write_input(data, size, "input.hair");
    fuzz::expect_errors([&] { (void)io::read_hair_file(path); });
    return fuzz::expect_errors([&] { (void)io::read_hair_file(path, 0.01f); });
}
