// The bsdfs (materials): diffuse, dielectric, conductor and roughconductor, and the
// fiber models hair (Chiang et al. 2016) and Loom's thread.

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
#include <loom/fiber/chiang.h>
#include <loom/fiber/thread.h>
#include <loom/io/formats/text_scan.h>
#include <loom/io/scene/scene_bsdfs.h>
#include <loom/io/scene/scene_properties.h>
#include <loom/io/schemas/fit_json.h>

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

/// \brief An index of refraction given as a number or by name (any letter case), as
/// Mitsuba's int_ior / ext_ior; \p fallback names the default.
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

/// \brief The absorption of a `hair` bsdf: `sigma_a` (times `scale`), the melanin
/// concentrations (Mitsuba's default 1.3 and 0.2), or Loom's `reflectance`.
RGB hair_absorption(const SceneObject& bsdf, Float beta_n) {
    const bool sigma_a = has(bsdf, "sigma_a");
    const bool eumelanin = has(bsdf, "eumelanin"), pheomelanin = has(bsdf, "pheomelanin");
    const bool color = has(bsdf, "reflectance");
    if (int(sigma_a) + int(eumelanin || pheomelanin) + int(color) > 1)
        fail(bsdf, fmt::format("{}: give the absorption one way: sigma_a, "
                               "eumelanin/pheomelanin or reflectance",
                               bsdf.label()));
    if (sigma_a)
        return bsdf.get_rgb("sigma_a") * Float(float_at_least(bsdf, "scale", 1, 0));
    if (color) {
        const RGB reflectance = bsdf.get_rgb("reflectance");
        return checked(bsdf,
                       [&] { return fiber::sigma_a_from_color(reflectance, beta_n); });
    }
    const Float eu = Float(bsdf.get_float("eumelanin", 1.3));
    const Float pheo = Float(bsdf.get_float("pheomelanin", 0.2));
    return checked(bsdf, [&] { return fiber::sigma_a_from_melanin(eu, pheo); });
}

/// Mitsuba's `hair` (Chiang et al. 2016).
render::Material hair_bsdf(const SceneObject& bsdf) {
    fiber::ChiangParams<Float, 3> p;
    p.beta_m = Float(bsdf.get_float("longitudinal_roughness", 0.3));
    p.beta_n = Float(bsdf.get_float("azimuthal_roughness", 0.3));
    p.alpha = Float(bsdf.get_float("scale_tilt", 2));
    p.eta = Float(ior(bsdf, "int_ior", "amber") / ior(bsdf, "ext_ior", "air"));
    p.sigma_a = hair_absorption(bsdf, p.beta_n);
    return checked(
        bsdf, [&] { return render::FiberMaterial{fiber::ChiangBcsdf<Float, 3>(p)}; },
        " (beta_m is longitudinal_roughness, beta_n azimuthal_roughness, alpha "
        "scale_tilt, eta int_ior / ext_ior)");
}

/// Loom's `thread`: a loom.thread/1 file, optionally with its sigma_a replaced and its
/// longitudinal roughnesses scaled by alpha_scale.
render::Material thread_bsdf(const SceneObject& bsdf) {
    fiber::ThreadParams<double, 3> p = read_thread_file(existing_file(bsdf));
    if (has(bsdf, "sigma_a")) {
        const RGB sigma_a = bsdf.get_rgb("sigma_a");
        for (int i = 0; i < 3; ++i) p.sigma_a[i] = double(sigma_a[i]);
    }
    // alpha_scale multiplies the three longitudinal roughnesses (supplement Fig. 12's
    // sweep); the model then checks that they stay in [0.01, 1].
    const double alpha_scale = bsdf.get_float("alpha_scale", 1.0);
    for (double& a : p.beta_m) a *= alpha_scale;
    return checked(bsdf, [&] {
        return render::FiberMaterial{
            fiber::ThreadBcsdf<Float, 3>(fiber::cast_params<Float>(p))};
    });
}

}  // namespace

render::Material build_bsdf(const SceneObject& bsdf) {
    if (bsdf.type == "diffuse") return diffuse_bsdf(bsdf);
    if (bsdf.type == "dielectric") return dielectric_bsdf(bsdf);
    if (bsdf.type == "conductor" || bsdf.type == "roughconductor")
        return conductor_bsdf(bsdf);
    if (bsdf.type == "hair") return hair_bsdf(bsdf);
    if (bsdf.type == "thread") return thread_bsdf(bsdf);
    unsupported_type(bsdf);
}

bool is_fiber(const render::Material& m) {
    return std::holds_alternative<render::FiberMaterial>(m);
}

}  // namespace loom::io::plugins
