// libFuzzer target: io::parse_scene_string on a Mitsuba 3 scene, then write_scene_xml of
// what it parsed and the parse of that text (which must give the same tree, so it must
// not fail).

#include <cstdio>
#include <cstdlib>

#include <loom/io/scene/scene_xml.h>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace loom;
    fuzz::install_assets();  // what <include> names
    std::shared_ptr<const io::SceneObject> root;
    fuzz::expect_errors([&] {
        root = io::parse_scene_string(fuzz::as_text(data, size), fuzz::scratch_dir());
    });
    if (!root) return 0;
    // write_scene_xml may refuse what Mitsuba XML cannot express; what it writes must
    // read back.
    std::string text;
    fuzz::expect_errors([&] { text = io::write_scene_xml(*root); });
    if (text.empty()) return 0;
    try {
        (void)io::parse_scene_string(text, fuzz::scratch_dir());
    } catch (const Error& e) {
        std::fprintf(stderr, "written scene does not read back: %s\n", e.what());
        std::abort();
    }
    return 0;
}
