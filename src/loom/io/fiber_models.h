#pragma once

// The io half of the fiber-model registry. The model half lives with each model in
// fiber/: its name (the bsdf plugin's type), its named parameters with their bounds
// (for_each_param), and its place in the closed list fiber::Bcsdf.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include <loom/fiber/bcsdf.h>
#include <loom/io/scene/scene_xml.h>
#include <loom/io/schemas/fit_json.h>
#include <loom/render/material.h>

namespace loom::io {

/// \brief How scenes and files spell the fiber model \p Model: one entry per alternative
/// of fiber::Bcsdf (build_fiber_bsdf fails to compile for a model without one). Each has
///   - `build(bsdf)`: the scene-XML plugin of type Model::name (docs/scenes.md);
///   - `bsdf_xml(...)`: a `<bsdf>` element that this plugin reads back to the given
///     parameters, indented as a child of `<scene>`;
///   - `to_json(...)`, and `read_file(path)` where the model has a file schema.
template <typename Model>
struct FiberModelIo;

/// Mitsuba's `hair` (Chiang et al. 2016). It has no file schema: its JSON is the
/// `params` object of `loom.furnace/1`.
template <>
struct FiberModelIo<fiber::ChiangBcsdf<Float, 3>> {
    using Params = fiber::ChiangParams<Float, 3>;

    /// \brief The fiber of \p bsdf: roughnesses, scale tilt, eta = int_ior / ext_ior and
    /// the absorption one of three ways (sigma_a times scale, melanin, or reflectance).
    /// Throws Error at \p bsdf's file:line for a value out of range.
    static render::Material build(const SceneObject& bsdf);

    /// \brief The `hair` bsdf of \p p with id \p id (a plain name): sigma_a, the two
    /// roughnesses, the scale tilt, and eta as int_ior, so that it reads back as eta over
    /// Mitsuba's default ext_ior (air).
    static std::string bsdf_xml(const Params& p, std::string_view id);

    /// {"model": "chiang", eta, sigma_a, beta_m, beta_n, alpha_deg}, each number the
    /// shortest decimal that reads back to its Float.
    static nlohmann::ordered_json to_json(const Params& p);
};

/// \brief Loom's `thread`: the fiber model of a `loom.thread/1` file, a thread BCSDF
/// (fit_json.h) or an inverted Chiang fiber (fiber_json.h).
template <>
struct FiberModelIo<fiber::ThreadBcsdf<Float, 3>> {
    using Params = fiber::ThreadParams<double, 3>;

    /// \brief The thread or fiber of \p bsdf's file, its sigma_a and cuticle tilt
    /// replaced if given (sigma_a, scale_tilt) and its longitudinal roughnesses times
    /// alpha_scale. Throws Error for a missing or
    /// invalid file, or a value out of range.
    static render::Material build(const SceneObject& bsdf);

    /// \brief The `thread` bsdf with id \p id that reads the `loom.thread/1` file \p file
    /// (plain names, \p file relative to the scene's directory); to_json's document of
    /// the parameters goes in that file.
    static std::string bsdf_xml(std::string_view id, std::string_view file);

    static constexpr auto to_json = &thread_to_json;
    static constexpr auto read_file = &read_thread_file;
};

/// \brief The fiber model of \p bsdf, built by the entry whose model is named
/// \p bsdf.type; nullopt if no fiber model has that name.
std::optional<render::Material> build_fiber_bsdf(const SceneObject& bsdf);

}  // namespace loom::io
