// libFuzzer target: io::read_thread_file on a loom.thread/1 file.

#include <loom/io/schemas/fit_json.h>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto path = loom::fuzz::write_input(data, size, "input.thread.json");
    return loom::fuzz::expect_errors([&] { (void)loom::io::read_thread_file(path); });
}
