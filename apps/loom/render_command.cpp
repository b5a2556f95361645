// loom render: a Mitsuba 3 scene (Loom's subset, docs/scenes.md) through the path tracer.

#include <filesystem>
#include <map>
#include <memory>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <loom/core/atomic_file.h>
#include <loom/core/error.h>
#include <loom/core/interrupt.h>
#include <loom/core/parallel.h>
#include <loom/io/formats/image_file.h>
#include <loom/io/scene/scene_build.h>
#include <loom/io/scene/scene_xml.h>
#include <loom/render/path_tracer.h>

#include "arguments.h"
#include "commands.h"

namespace loom::app {

namespace {

struct RenderArgs {
    std::string scene, out = "render.exr", print_scene;
    std::vector<std::string> defines;
    int spp = 0;  ///< 0: the scene's
    std::uint64_t seed = 0;
    CLI::Option* seed_option = nullptr;  ///< not given: the scene's seed
    bool no_preview = false;
};

io::SceneDefines parse_defines(const std::vector<std::string>& defines) {
    io::SceneDefines out;
    for (const std::string& d : defines) {
        const std::size_t eq = d.find('=');
        require(eq != std::string::npos && eq > 0,
                fmt::format("-D expects name=value, got '{}'", d), "command line");
        out[d.substr(0, eq)] = d.substr(eq + 1);
    }
    return out;
}

void run(const RenderArgs& a) {
    const std::filesystem::path out(a.out);
    const std::string ext = out.extension().string();
    require(ext == ".exr" || ext == ".png" || ext == ".pfm",
            fmt::format("--out must end in .exr, .png or .pfm, got '{}'", a.out),
            "command line");
    // What will be written, checked before the minutes of rendering.
    if (!a.print_scene.empty()) {
        check_output_file(a.print_scene);
    } else {
        check_output_file(out);
        if (ext == ".exr" && !a.no_preview)
            check_output_file(std::filesystem::path(out).replace_extension(".png"));
    }
    // The filenames in the tree are resolved against the scene's path: from an absolute
    // one, a printed scene reads the same files wherever it is written.
    const std::filesystem::path scene_path = a.print_scene.empty()
                                                 ? std::filesystem::path(a.scene)
                                                 : std::filesystem::absolute(a.scene);
    const std::shared_ptr<const io::SceneObject> root =
        io::parse_scene_file(scene_path, parse_defines(a.defines));
    if (!a.print_scene.empty()) {
        write_file_atomic(a.print_scene, io::write_scene_xml(*root));
        spdlog::info("{}: the scene as read written to {}", a.scene, a.print_scene);
        return;
    }
    const render::Scene scene = io::build_scene(*root);
    render::RenderOptions options;
    if (a.seed_option->count() > 0) options.seed = a.seed;
    options.spp = a.spp;
    InterruptGuard interrupt;
    options.stop = &interrupt.flag();
    spdlog::info("{}: {} x {} pixels, {} spp, {} shapes, {} threads", a.scene,
                 scene.camera.width, scene.camera.height, a.spp > 0 ? a.spp : scene.spp,
                 scene.shapes.size(), thread_count());
    const render::RenderResult r = render::render(scene, options);
    io::write_image(out, r.image);
    if (ext == ".exr" && !a.no_preview) {
        std::filesystem::path png = out;
        io::write_image(png.replace_extension(".png"), r.image);
    }
    spdlog::info("rendered in {:.2f} s ({:.3g} samples/s): {}", r.seconds,
                 double(r.samples) / std::max(r.seconds, 1e-9), a.out);
    if (r.tiles_done < r.tiles) {
        spdlog::warn("interrupted: {} of {} tiles finished, the rest left black in {}",
                     r.tiles_done, r.tiles, a.out);
        throw Interrupted{};
    }
}

}  // namespace

void add_render_command(CLI::App& app) {
    auto a = std::make_shared<RenderArgs>();
    CLI::App* cmd = app.add_subcommand(
        "render", "Render a Mitsuba 3 scene (Loom's subset) with the path tracer");
    cmd->add_option("scene", a->scene, "Scene file (Mitsuba 3 XML)")->required();
    cmd->add_option("-D", a->defines, "Set a scene default: -D name=value (repeatable)");
    cmd->add_option("--spp", a->spp, "Samples per pixel (default: the scene's sampler)")
        ->check(integer_in(1, 1 << 20));
    a->seed_option =
        cmd->add_option("--seed", a->seed, "Sampler seed (default: the scene's)")
            ->check(seed_value());
    cmd->add_option("--out", a->out, "Image to write: .exr (linear), .png (sRGB) or .pfm")
        ->capture_default_str();
    cmd->add_option("--print-scene", a->print_scene,
                    "Write the scene as read (defines applied, includes inlined) to this "
                    "Mitsuba 3 XML file and exit without rendering");
    cmd->add_flag("--no-preview", a->no_preview,
                  "With an .exr, do not also write a .png preview beside it");
    cmd->callback([a] { run(*a); });
}

}  // namespace loom::app
