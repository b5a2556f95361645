// libFuzzer target: io::read_wif_file on a Weaving Information File.

#include <loom/io/formats/wif_file.h>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto path = loom::fuzz::write_input(data, size, "input.wif");
    return loom::fuzz::expect_errors([&] { (void)loom::io::read_wif_file(path); });
}
