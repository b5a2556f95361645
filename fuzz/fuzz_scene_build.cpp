// libFuzzer target: io::parse_scene_string then io::build_scene (the renderer's scene,
// with every file it names read; no rendering). Relative filenames resolve in the
// scratch directory, which holds fuzz/assets/.

#include <loom/io/scene/scene_build.h>
#include <loom/io/scene/scene_xml.h>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace loom;
    fuzz::install_assets();
    return fuzz::expect_errors([&] {
        const auto root =
            io::parse_scene_string(fuzz::as_text(data, size), fuzz::scratch_dir());
        (void)io::build_scene(*root);
    });
}
