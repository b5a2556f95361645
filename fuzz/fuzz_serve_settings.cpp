// libFuzzer target: the settings a client posts to `loom serve` (POST /settings: the body
// parsed as JSON, then serve::updated, which must refuse what it cannot take with a
// loom::Error).

#include <nlohmann/json.hpp>

#include <loom/serve/cloth_settings.h>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return loom::fuzz::expect_errors([&] {
        const nlohmann::json doc =
            nlohmann::json::parse(data, data + size, nullptr, false);
        if (doc.is_discarded()) return;  // the server answers "not JSON"
        const loom::serve::ClothSettings s = loom::serve::updated({}, doc);
        (void)loom::serve::to_json(s).dump();
    });
}
