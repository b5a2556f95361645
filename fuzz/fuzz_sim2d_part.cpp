// libFuzzer target: a loom.sim2d-part/1 or sim3d-part/1 file read as `loom merge` reads
// it (io::read_sim2d_part), then merged alone (an error unless it is shard 1/1),
// normalised and written as the run's document.

#include <loom/io/schemas/sim2d_json.h>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace loom;
    const auto path = fuzz::write_input(data, size, "input.part.json");
    return fuzz::expect_errors([&] {
        io::Sim2dPart part = io::read_sim2d_part(path);
        const sim2d::Sim2dRun run = sim2d::normalise(
            part.params, sim2d::merge_tallies(part.params, {std::move(part.tallies)}));
        (void)io::sim2d_to_json(part.params, part.fibers_label, run).dump();
    });
}
