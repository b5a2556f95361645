#pragma once

#include <filesystem>
#include <optional>

#include <loom/render/shape_data.h>

namespace loom::io {

/// \brief Reads the text file of Mitsuba 3's `bsplinecurve` and `linearcurve` shapes
/// (what io::mitsuba_curves writes) into strands of the given \p basis.
///
/// One control point per line, `x y z radius` separated by spaces or tabs; a line that
/// is empty (or holds only whitespace) ends a strand, and several in a row end one. CRLF
/// line ends are accepted. Like Mitsuba there is no comment syntax.
///
/// \param basis Bspline strands need at least 4 control points, Linear ones 2; a shorter
///              strand is an error, as it is in Mitsuba, not dropped.
/// \return the strands in file order, with \p basis.
///
/// Throws Error naming file:line for a line that is not exactly four numbers, a NaN or
/// infinite value, a negative radius, or a strand too short for \p basis; Error naming
/// the file when it cannot be read or has no control points.
render::CurveSet read_curve_file(const std::filesystem::path& path,
                                 render::CurveBasis basis);

/// \brief Reads Cem Yuksel's binary `.hair` format (cemyuksel.com/research/hairmodels):
/// a 128-byte little-endian header ("HAIR", strand count, point count, array bit-field,
/// default segments, thickness, transparency and colour, 88 bytes of text) followed by
/// the arrays its bits name: uint16 segments per strand, float xyz points, float
/// thickness, transparency and rgb colour per point.
///
/// The points are samples *on* the strand, not spline control points (pbrt's cyhair2pbrt
/// passes them through Catmull-Rom; Mitsuba 3 has no .hair reader), so the strands come
/// back with the Linear basis: the polyline through the samples. Coordinates are kept as
/// stored (Cem's models mix y-up and z-up). Thickness is a diameter (pbrt's "width"), so
/// radius = thickness / 2. Transparency and colour are skipped. A strand of a single
/// point (0 segments) is dropped with a warning on the log.
///
/// \param default_radius the radius of every point when the file has no thickness array;
///                       when unset, half the header's default thickness.
///
/// Throws Error naming the file for: a wrong signature, a file shorter or longer than
/// its header's arrays, no points array, segment counts that do not add up to the point
/// count, unknown array bits, a NaN or infinite point, a negative or non-finite
/// thickness, no strand of 2 or more points, and (without a thickness array) a
/// \p default_radius, or else header default thickness, that is not positive and finite.
render::CurveSet read_hair_file(const std::filesystem::path& path,
                                std::optional<float> default_radius = std::nullopt);

}  // namespace loom::io
