#include <string>
#include <vector>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/io/scene/scene_bsdfs.h>
#include <loom/io/scene/scene_properties.h>
#include <loom/io/scene/scene_xml.h>
#include <loom/io/scene/yarn_bsdfs.h>

namespace loom::io {

namespace {

/// One property tag of a bsdf (`<float name="scale_tilt" value="2"/>`).
struct PropertyTag {
    const char* tag;
    const char* name;
    std::string value;
};

/// The yarns file of two bsdfs of \p type with \p properties, ids warp and weft.
std::string yarns_file(std::string_view type, const std::vector<PropertyTag>& properties,
                       std::string_view comment) {
    std::string bsdfs;
    for (const char* id : {"warp", "weft"}) {
        bsdfs += fmt::format("    <bsdf type=\"{}\" id=\"{}\">\n", type, id);
        for (const PropertyTag& p : properties)
            bsdfs += fmt::format("        <{} name=\"{}\" value=\"{}\"/>\n", p.tag,
                                 p.name, p.value);
        bsdfs += "    </bsdf>\n";
    }
    return fmt::format("<!-- {} -->\n<scene version=\"3.0.0\">\n{}</scene>\n", comment,
                       bsdfs);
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
            plugins::fail(*bsdf, fmt::format("the {} yarns need a fiber bsdf (hair or "
                                             "thread), not {}",
                                             id, bsdf->label()));
    }
    return materials;
}

std::string yarn_bsdfs_xml(const fiber::ChiangParams<Float, 3>& fiber,
                           std::string_view comment) {
    return yarns_file(
        "hair",
        {{"rgb", "sigma_a",
          fmt::format("{}, {}, {}", fiber.sigma_a[0], fiber.sigma_a[1],
                      fiber.sigma_a[2])},
         {"float", "longitudinal_roughness", fmt::format("{}", fiber.beta_m)},
         {"float", "azimuthal_roughness", fmt::format("{}", fiber.beta_n)},
         {"float", "scale_tilt", fmt::format("{}", fiber.alpha)},
         {"float", "int_ior", fmt::format("{}", fiber.eta)}},
        comment);
}

std::string yarn_bsdfs_xml(const std::string& thread_file, std::string_view comment) {
    return yarns_file("thread", {{"string", "filename", thread_file}}, comment);
}

}  // namespace loom::io
