// libFuzzer target: io::read_mesh_file on a PLY file (ascii, binary little and big
// endian: the seeds hold all three).

#include <loom/io/formats/mesh_file.h>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto path = loom::fuzz::write_input(data, size, "input.ply");
    return loom::fuzz::expect_errors([&] { (void)loom::io::read_mesh_file(path); });
}
