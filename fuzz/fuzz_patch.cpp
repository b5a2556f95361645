// libFuzzer target: the loom.patch/1 reader that the `patch` shape and the `fabric` bsdf
// share (io::read_patch_file).

#include <loom/io/schemas/patch_json.h>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto path = loom::fuzz::write_input(data, size, "input.patch.json");
    return loom::fuzz::expect_errors([&] { (void)loom::io::read_patch_file(path); });
}
