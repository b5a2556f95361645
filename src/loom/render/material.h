#pragma once

#include <optional>
#include <variant>

#include <loom/fiber/bcsdf.h>
#include <loom/math/frame.h>
#include <loom/render/surface_bsdf.h>

namespace loom::render {

/// A fiber or thread scattering model on curves (Mitsuba's `hair`, Loom's `thread`).
struct FiberMaterial {
    fiber::Bcsdf model;
};

/// The closed list of materials; dispatch is by std::visit (lajolla's pattern).
using Material = std::variant<Diffuse, Dielectric, Conductor, FiberMaterial>;

/// \brief The local geometry a material is evaluated in.
///
/// For surfaces, \c frame.z is the shading normal (outward as the shape defines it); for
/// fibers, the fiber frame of fiber_frame.h (x the tangent, y the surface normal) and
/// \c h the offset across the fiber of the hit.
struct ShadingFrame {
    Frame<float> frame;
    bool fiber = false;
};

/// A sampled direction in world space; \c weight = f |cos| / pdf.
struct MaterialSample {
    Vec3f wi;
    RGB weight;
    float pdf = 0;
    bool delta = false;
};

/// True if \p m scatters only into Dirac directions (light sampling is pointless).
bool is_delta(const Material& m);

/// f |cos theta_i| (for fibers the projected BCSDF) of world directions wo, wi.
RGB eval(const Material& m, const ShadingFrame& s, const Vec3f& wo, const Vec3f& wi);

/// The solid-angle density with which sample() returns \p wi.
float pdf(const Material& m, const ShadingFrame& s, const Vec3f& wo, const Vec3f& wi);

/// A direction from \p m's sampling routine, or nullopt if the path ends here.
std::optional<MaterialSample> sample(const Material& m, const ShadingFrame& s,
                                     const Vec3f& wo, float uc, Point2f u);

}  // namespace loom::render
