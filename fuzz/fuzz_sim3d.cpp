// libFuzzer target: a loom.sim3d/1 file read as the target of `loom fit`
// (io::read_sim2d_file, then a short fit; fit_target.h).

#include "fit_target.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto path = loom::fuzz::write_input(data, size, "input.sim3d.json");
    return loom::fuzz::expect_errors([&] { loom::fuzz::read_and_fit(path); });
}
