// libFuzzer target: io::read_fiber_file on a loom.thread/1 file (a thread BCSDF or a
// Chiang fiber).

#include <loom/io/schemas/fiber_json.h>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto path = loom::fuzz::write_input(data, size, "input.thread.json");
    return loom::fuzz::expect_errors([&] { (void)loom::io::read_fiber_file(path); });
}
