#include <string>
#include <string_view>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/fiber/bcsdf.h>
#include <loom/io/fiber_models.h>
#include <loom/io/scene/scene_bsdfs.h>
#include <loom/io/scene/scene_properties.h>
#include <loom/io/scene/scene_xml.h>
#include <loom/io/scene/yarn_bsdfs.h>

namespace loom::io {

namespace {

/// A yarns file headed by the XML comment \p comment, whose `warp` and `weft` are the
/// bsdf elements \p bsdf_xml(id) writes (fiber_models.h).
template <typename BsdfXml>
std::string yarns_file(BsdfXml&& bsdf_xml, std::string_view comment) {
    return fmt::format("<!-- {} -->\n<scene version=\"3.0.0\">\n{}{}</scene>\n", comment,
                       bsdf_xml("warp"), bsdf_xml("weft"));
}

}  // namespace

std::array<render::Material, 2> read_yarn_bsdfs(const std::filesystem::path& path) {
    const std::shared_ptr<const SceneObject> root = parse_scene_file(path);
    std::array<plugins::ObjectPtr, 2> bsdfs;
    for (const plugins::ObjectPtr& bsdf : root->children_of("bsdf"))
        for (int role = 0; role < 2; ++role)
            if (bsdf->id == (role == 0 ? "warp" : "weft"))
                bsdfs[std::size_t(role)] = bsdf;
    std::array<render::Material, 2> materials;
    for (int role = 0; role < 2; ++role) {
        const char* id = role == 0 ? "warp" : "weft";
        const plugins::ObjectPtr& bsdf = bsdfs[std::size_t(role)];
        if (!bsdf)
            throw Error(
                fmt::format("no bsdf with id '{}' (a yarns file defines the fiber "
                            "bsdfs 'warp' and 'weft')",
                            id),
                path.string());
        materials[std::size_t(role)] = plugins::build_bsdf(*bsdf);
        bsdf->check_all_used();
        if (!plugins::is_fiber(materials[std::size_t(role)]))
            plugins::fail(*bsdf,
                          fmt::format("the {} yarns need a fiber bsdf ({}), not {}", id,
                                      fiber::model_names(), bsdf->label()));
    }
    return materials;
}

std::string yarn_bsdfs_xml(const fiber::ChiangParams<Float, 3>& fiber,
                           std::string_view comment) {
    return yarns_file(
        [&](std::string_view id) {
            return FiberModelIo<fiber::ChiangBcsdf<Float, 3>>::bsdf_xml(fiber, id);
        },
        comment);
}

std::string yarn_bsdfs_xml(const std::string& thread_file, std::string_view comment) {
    return yarns_file(
        [&](std::string_view id) {
            return FiberModelIo<fiber::ThreadBcsdf<Float, 3>>::bsdf_xml(id, thread_file);
        },
        comment);
}

}  // namespace loom::io
