// libFuzzer target: io::read_capture_file on a loom.capture/1 file. The images and curve
// files it names resolve in the scratch directory, which holds small ones
// (fuzz::install_assets).

#include <loom/io/schemas/capture_json.h>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace loom;
    fuzz::install_assets();
    const auto path = fuzz::write_input(data, size, "input.capture.json");
    return fuzz::expect_errors([&] { (void)io::read_capture_file(path); });
}
