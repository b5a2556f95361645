// The io entries of the fiber models: Mitsuba's `hair` (Chiang et al. 2016) and Loom's
// `thread`, and the dispatch over fiber::Bcsdf that finds a bsdf's entry by its type.

#include <string>

#include <fmt/format.h>

#include <loom/core/error.h>
#include <loom/io/fiber_models.h>
#include <loom/io/scene/scene_bsdfs.h>
#include <loom/io/scene/scene_properties.h>
#include <loom/io/schemas/fiber_json.h>
#include <loom/io/schemas/json_read.h>

namespace loom::io {

namespace {

using plugins::checked;
using plugins::existing_file;
using plugins::fail;
using plugins::float_at_least;
using plugins::has;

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

/// The longitudinal roughnesses of \p p times \p factor.
void scale_longitudinal_roughness(fiber::ThreadParams<double, 3>& p, double factor) {
    for (double& a : p.beta_m) a *= factor;
}
void scale_longitudinal_roughness(fiber::ChiangParams<double, 3>& p, double factor) {
    p.beta_m *= factor;
}

/// Sets the cuticle tilt of \p p to \p degrees.
void set_tilt(fiber::ThreadParams<double, 3>& p, double degrees) {
    p.tilt = degrees;
}
void set_tilt(fiber::ChiangParams<double, 3>& p, double degrees) {
    p.alpha = degrees;
}

/// The fiber material of \p bsdf if its type is \p Model's name.
template <typename Model>
std::optional<render::Material> build_if_named(const SceneObject& bsdf) {
    if (bsdf.type != Model::name) return std::nullopt;
    return FiberModelIo<Model>::build(bsdf);
}

}  // namespace

render::Material FiberModelIo<fiber::ChiangBcsdf<Float, 3>>::build(
    const SceneObject& bsdf) {
    fiber::ChiangParams<Float, 3> p;
    p.beta_m = Float(bsdf.get_float("longitudinal_roughness", 0.3));
    p.beta_n = Float(bsdf.get_float("azimuthal_roughness", 0.3));
    p.alpha = Float(bsdf.get_float("scale_tilt", 2));
    p.eta = Float(plugins::ior(bsdf, "int_ior", "amber")
                  / plugins::ior(bsdf, "ext_ior", "air"));
    p.sigma_a = hair_absorption(bsdf, p.beta_n);
    return checked(
        bsdf, [&] { return render::FiberMaterial{fiber::ChiangBcsdf<Float, 3>(p)}; },
        " (beta_m is longitudinal_roughness, beta_n azimuthal_roughness, alpha "
        "scale_tilt, eta int_ior / ext_ior)");
}

std::string FiberModelIo<fiber::ChiangBcsdf<Float, 3>>::bsdf_xml(const Params& p,
                                                                 std::string_view id) {
    return fmt::format(R"(    <bsdf type="hair" id="{}">
        <rgb name="sigma_a" value="{}, {}, {}"/>
        <float name="longitudinal_roughness" value="{}"/>
        <float name="azimuthal_roughness" value="{}"/>
        <float name="scale_tilt" value="{}"/>
        <float name="int_ior" value="{}"/>
    </bsdf>
)",
                       id, p.sigma_a[0], p.sigma_a[1], p.sigma_a[2], p.beta_m, p.beta_n,
                       p.alpha, p.eta);
}

nlohmann::ordered_json FiberModelIo<fiber::ChiangBcsdf<Float, 3>>::to_json(
    const Params& p) {
    return {{"model", "chiang"},
            {"eta", shortest(p.eta)},
            {"sigma_a",
             {shortest(p.sigma_a[0]), shortest(p.sigma_a[1]), shortest(p.sigma_a[2])}},
            {"beta_m", shortest(p.beta_m)},
            {"beta_n", shortest(p.beta_n)},
            {"alpha_deg", shortest(p.alpha)}};
}

render::Material FiberModelIo<fiber::ThreadBcsdf<Float, 3>>::build(
    const SceneObject& bsdf) {
    inverse::FiberParams fiber_params = read_fiber_file(existing_file(bsdf));
    // alpha_scale multiplies the longitudinal roughnesses (supplement Fig. 12's sweep);
    // the model then checks that they stay in [0.01, 1].
    const double alpha_scale = bsdf.get_float("alpha_scale", 1.0);
    std::visit(
        [&](auto& p) {
            if (has(bsdf, "sigma_a")) {
                const RGB sigma_a = bsdf.get_rgb("sigma_a");
                for (int i = 0; i < 3; ++i) p.sigma_a[i] = double(sigma_a[i]);
            }
            if (has(bsdf, "scale_tilt")) set_tilt(p, bsdf.get_float("scale_tilt"));
            scale_longitudinal_roughness(p, alpha_scale);
        },
        fiber_params);
    return checked(bsdf, [&] { return inverse::fiber_material(fiber_params); });
}

std::string FiberModelIo<fiber::ThreadBcsdf<Float, 3>>::bsdf_xml(std::string_view id,
                                                                 std::string_view file) {
    return fmt::format(R"(    <bsdf type="thread" id="{}">
        <string name="filename" value="{}"/>
    </bsdf>
)",
                       id, file);
}

std::optional<render::Material> build_fiber_bsdf(const SceneObject& bsdf) {
    std::optional<render::Material> out;
    fiber::for_each_model([&](auto model) {
        if (!out) out = build_if_named<typename decltype(model)::type>(bsdf);
    });
    return out;
}

}  // namespace loom::io
