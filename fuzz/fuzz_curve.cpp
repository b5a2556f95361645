// libFuzzer target: io::read_curve_file on Mitsuba curve text, as B-spline and as
// linear strands.

#include <loom/io/formats/curve_file.h>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace loom;
    const auto path = fuzz::write_input(data, size, "input.txt");
    fuzz::expect_errors(
        [&] { (void)io::read_curve_file(path, render::CurveBasis::Bspline); });
    return fuzz::expect_errors(
        [&] { (void)io::read_curve_file(path, render::CurveBasis::Linear); });
}
