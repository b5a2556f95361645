#pragma once

#include <filesystem>
#include <optional>

#include <loom/inverse/capture.h>

namespace loom::io {

/// \brief The most photos a `loom.capture/1` file may list.
inline constexpr int k_max_capture_photos = 64;

/// \brief The most lights (of all types) one photo of a capture may list.
inline constexpr int k_max_capture_lights = 64;

/// \brief The largest width or height, in pixels, of a capture's photos.
inline constexpr int k_max_capture_image_side = 8192;

/// \brief Reads a `loom.capture/1` file (docs/capture.md): the thread, and per photo its
/// image, mask, camera and lights.
///
/// Paths inside are relative to the file's directory. Each image is read with
/// read_image and its `exposure` (stops); the camera's film takes the image's size. A
/// mask is read with read_image and binarised: 1 (in every channel) where the mean of
/// its channels is > 0.5, else 0. Point, directional and constant lights become
/// Photo::lights, area lights Photo::emitters: a two-triangle rectangle facing its
/// `normal` with Shape::material 0, so whoever renders the capture must put the
/// emitters' material at index 0 of Scene::materials. A "straight" thread becomes
/// inverse::straight_thread_curves, a "curves" thread read_curve_file; either sets
/// Capture::thread_radius to the thread's `radius`.
///
/// Throws Error, on one line, naming the file and the JSON path of the first problem
/// ("capture.json: photos[1].camera.fov"): invalid JSON or another schema, a missing,
/// mistyped or unknown field, a number out of range, no photos or more than
/// k_max_capture_photos, a duplicate or malformed photo name, an unknown light type,
/// an unreadable image or curve file, an image larger than k_max_capture_image_side,
/// and a mask of another size than its image.
inverse::Capture read_capture_file(const std::filesystem::path& json);

/// \brief Writes \p capture as the `loom.capture/1` file \p json and, beside it, each
/// photo's image as `<name>.exr` (exposure 0), its mask (if any) as `<name>_mask.png`
/// (binarised as read_capture_file does) and, unless \p straight is given, the thread as
/// `<json stem>_plies.txt` (Mitsuba curve text). The directory is created if needed and
/// every file is written atomically, the JSON last.
///
/// \param straight When set, the thread is written as this straight thread; Capture's
///                 thread must then be straight_thread_curves(*straight) and its
///                 thread_radius straight->thread_radius.
///
/// Throws Error naming \p json for what the format cannot hold or read back the same:
/// a photo count outside [1, k_max_capture_photos], photo names that are malformed
/// (docs/capture.md) or repeated, an empty or oversized image, a mask or camera film
/// of another size than its image, an environment map, an emitter that is not a
/// rectangle as read_capture_file makes them, a thread that does not match \p straight,
/// and NaN or infinite numbers.
void write_capture_file(const std::filesystem::path& json,
                        const inverse::Capture& capture,
                        const std::optional<inverse::StraightThread>& straight);

}  // namespace loom::io
