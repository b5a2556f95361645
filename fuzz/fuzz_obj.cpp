// libFuzzer target: io::read_mesh_file on a Wavefront OBJ file.

#include <loom/io/formats/mesh_file.h>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto path = loom::fuzz::write_input(data, size, "input.obj");
    return loom::fuzz::expect_errors([&] { (void)loom::io::read_mesh_file(path); });
}
