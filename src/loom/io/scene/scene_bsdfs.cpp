// The bsdfs (materials): diffuse, dielectric, conductor and roughconductor; the fiber
// models' plugins are their io entries (fiber_models.h).

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <loom/core/error.h>
#include <loom/io/fiber_models.h>
#include <loom/io/formats/text_scan.h>
#include <loom/io/scene/scene_bsdfs.h>
#include <loom/io/scene/scene_properties.h>

namespace loom::io::plugins {

namespace {

using detail::lower;

/// Mitsuba 3's named indices of refraction (include/mitsuba/render/ior.h, after Hecht,
/// Optics), plus polycarbonate from Mitsuba 0.6's table.
constexpr std::array<std::pair<std::string_view, double>, 24> k_named_iors = {{
    {"vacuum", 1.0},      {"helium", 1.000036},        {"hydrogen", 1.000132},
    {"air", 1.000277},    {"carbon dioxide", 1.00045}, {"water", 1.3330},
    {"acetone", 1.36},    {"ethanol", 1.361},          {"carbon tetrachloride", 1.461},
    {"glycerol", 1.4729}, {"benzene", 1.501},          {"silicone oil", 1.52045},
    {"bromine", 1.661},   {"water ice", 1.31},         {"fused quartz", 1.458},
    {"pyrex", 1.470},     {"acrylic glass", 1.49},     {"polypropylene", 1.49},
    {"bk7", 1.5046},      {"sodium chloride", 1.544},  {"amber", 1.55},
    {"pet", 1.5750},      {"diamond", 2.419},          {"polycarbonate", 1.58},
}};

/// The index of refraction of the material \p name (lower case), if known.
std::optional<double> named_ior(std::string_view name) {
    for (const auto& [n, value] : k_named_iors)
        if (n == name) return value;
    return std::nullopt;
}

/// \brief Reads the optional factor \p name, which Loom supports only at its default 1.
void require_unit_factor(const SceneObject& bsdf, std::string_view name) {
    if (bsdf.get_rgb(name, RGB(1)) != RGB(1))
        throw Error(fmt::format("{} of {} must be 1 (Loom does not scale it)", name,
                                bsdf.label()),
                    where_of(bsdf, name));
}

/// `diffuse`: reflectance, default 0.5.
render::Material diffuse_bsdf(const SceneObject& bsdf) {
    return render::Diffuse{bsdf.get_rgb("reflectance", RGB(0.5f))};
}

/// `dielectric`: eta = int_ior / ext_ior (default bk7 in air).
render::Material dielectric_bsdf(const SceneObject& bsdf) {
    const double eta = ior(bsdf, "int_ior", "bk7") / ior(bsdf, "ext_ior", "air");
    require_unit_factor(bsdf, "specular_reflectance");
    require_unit_factor(bsdf, "specular_transmittance");
    return render::Dielectric{float(eta)};
}

/// The GGX roughness of a `roughconductor` (Mitsuba's default distribution, Beckmann,
/// is not implemented, so it must be asked for as ggx).
float rough_conductor_alpha(const SceneObject& bsdf) {
    if (!has(bsdf, "distribution"))
        fail(bsdf, fmt::format("{}: Loom implements distribution 'ggx' only and "
                               "Mitsuba's default is 'beckmann'; add <string "
                               "name=\"distribution\" value=\"ggx\"/>",
                               bsdf.label()));
    choice(bsdf, "distribution", "ggx", {"ggx"});
    bsdf.get_bool("sample_visible", true);  // Loom always samples visible normals
    return float(float_at_least(bsdf, "alpha", 0.1, 0));
}

/// `conductor` and `roughconductor`: material "none" (a perfect reflector) or eta, k.
render::Material conductor_bsdf(const SceneObject& bsdf) {
    const std::string material = bsdf.get_string("material", "none");
    if (material != "none")
        throw Error(fmt::format("named conductor material '{}' of {} is not supported; "
                                "give eta and k as rgb values",
                                material, bsdf.label()),
                    where_of(bsdf, "material"));
    render::Conductor c;
    c.eta = bsdf.get_rgb("eta", RGB(0));
    c.k = bsdf.get_rgb("k", RGB(1));
    c.specular = bsdf.get_rgb("specular_reflectance", RGB(1));
    if (bsdf.type == "roughconductor") c.alpha = rough_conductor_alpha(bsdf);
    return c;
}

}  // namespace

double ior(const SceneObject& bsdf, std::string_view name, std::string_view fallback) {
    const Property* p = bsdf.find(name);
    if (!p) return *named_ior(fallback);
    const auto* text = std::get_if<std::string>(&p->value);
    if (!text) return positive_float(bsdf, name, 0);
    if (std::optional<double> value = named_ior(lower(*text))) return *value;
    std::vector<std::string_view> names;
    for (const auto& entry : k_named_iors) names.push_back(entry.first);
    throw Error(fmt::format("unknown {} '{}' of {}; known materials: {}", name, *text,
                            bsdf.label(), fmt::join(names, ", ")),
                p->where.str());
}

render::Material build_bsdf(const SceneObject& bsdf) {
    if (bsdf.type == "diffuse") return diffuse_bsdf(bsdf);
    if (bsdf.type == "dielectric") return dielectric_bsdf(bsdf);
    if (bsdf.type == "conductor" || bsdf.type == "roughconductor")
        return conductor_bsdf(bsdf);
    if (std::optional<render::Material> fiber = build_fiber_bsdf(bsdf)) return *fiber;
    unsupported_type(bsdf);
}

bool is_fiber(const render::Material& m) {
    return std::holds_alternative<render::FiberMaterial>(m);
}

}  // namespace loom::io::plugins
