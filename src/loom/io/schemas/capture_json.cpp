#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <map>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <variant>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <loom/core/atomic_file.h>
#include <loom/core/error.h>
#include <loom/io/formats/curve_file.h>
#include <loom/io/formats/image_file.h>
#include <loom/io/formats/text_scan.h>
#include <loom/io/scene/scene_xml.h>
#include <loom/io/schemas/capture_json.h>
#include <loom/io/schemas/json_read.h>
#include <loom/render/camera.h>

namespace loom::io {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

/// Coordinates, sizes and light values beyond this magnitude are out of range: float
/// arithmetic on them would overflow.
using detail::k_max_magnitude;

/// Photo names are at most this long.
constexpr std::size_t k_max_name_length = 64;

/// The corners of a rectangle in its own frame, counter-clockwise seen from +z.
constexpr std::array<std::array<double, 2>, 4> k_corners = {
    {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}};

/// Its two triangles over k_corners, both facing +z.
const std::vector<std::array<std::uint32_t, 3>> k_rectangle_triangles = {{0, 1, 2},
                                                                         {0, 2, 3}};

// ---------------------------------------------------------------------------------------
// Rules shared by the reader and the writer

/// True for the characters of a photo name: letters, digits, '_', '-' and '.'.
bool is_name_char(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9')
           || c == '_' || c == '-' || c == '.';
}

/// True when \p name can name a photo (and its files): 1 to 64 name characters, the
/// first not '.'.
bool is_photo_name(const std::string& name) {
    return !name.empty() && name.size() <= k_max_name_length && name[0] != '.'
           && std::all_of(name.begin(), name.end(), is_name_char);
}

constexpr const char* k_photo_name_rule =
    "a photo name is 1 to 64 letters, digits, '_', '-' or '.', not starting with '.'";

/// True when \p m can be a camera's to_world: finite, last row 0 0 0 1, and an
/// invertible 3x3 part.
bool is_camera_transform(const Eigen::Matrix4d& m) {
    const double det = m.topLeftCorner<3, 3>().determinant();
    return m.allFinite() && m.row(3) == Eigen::RowVector4d(0, 0, 0, 1) && det != 0
           && std::isfinite(det);
}

/// The mask as read_capture_file holds it: 1 where the channels' mean is > 0.5, else 0.
render::Image binarised(const render::Image& mask) {
    render::Image out(mask.width, mask.height);
    std::transform(mask.pixels.begin(), mask.pixels.end(), out.pixels.begin(),
                   [](const Spectrum<float, 3>& p) {
                       return Spectrum<float, 3>(p.average() > 0.5f ? 1.0f : 0.0f);
                   });
    return out;
}

/// True when every pixel of \p image is finite.
bool all_finite(const render::Image& image) {
    return std::all_of(
        image.pixels.begin(), image.pixels.end(), [](const Spectrum<float, 3>& p) {
            return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
        });
}

// ---------------------------------------------------------------------------------------
// Reading: values of the document with their JSON paths

/// \brief A value of the document and its place: errors name the file and the JSON path
/// ("capture.json: photos[1].camera.fov").
class Node {
public:
    Node(const json& value, std::string file, std::string path)
        : m_value(value), m_file(std::move(file)), m_path(std::move(path)) {}

    const json& value() const { return m_value; }

    /// "file: path", or the file alone for the document.
    std::string where() const { return m_path.empty() ? m_file : m_file + ": " + m_path; }

    [[noreturn]] void fail(const std::string& what) const { throw Error(what, where()); }

    bool has(const char* key) const { return m_value.contains(key); }

    /// The member \p key of this object; Error when it is missing.
    Node operator[](const char* key) const {
        const auto it = m_value.find(key);
        if (it == m_value.end()) fail(fmt::format("missing field '{}'", key));
        return {*it, m_file, m_path.empty() ? key : m_path + "." + key};
    }

    /// The element \p i of this array.
    Node element(std::size_t i) const {
        return {m_value[i], m_file, fmt::format("{}[{}]", m_path, i)};
    }

    /// Throws unless this is an object.
    void require_object() const {
        if (!m_value.is_object()) fail("expected an object");
    }

    /// Throws unless this is an object whose fields are all in \p allowed.
    void allow(std::initializer_list<std::string_view> allowed) const {
        require_object();
        for (const auto& item : m_value.items())
            if (std::find(allowed.begin(), allowed.end(), item.key()) == allowed.end())
                fail(fmt::format("unknown field {}", json(item.key()).dump()));
    }

    /// The string field \p key (json_read's field).
    std::string text(const char* key) const {
        return field<std::string>(m_value, key, where());
    }

    /// The string field \p key, one of \p choices; the first when absent.
    std::string choice(const char* key,
                       std::initializer_list<std::string> choices) const {
        const std::string s =
            optional_field<std::string>(m_value, key, *choices.begin(), where());
        if (std::find(choices.begin(), choices.end(), s) == choices.end())
            (*this)[key].fail(
                fmt::format("expected \"{}\"", fmt::join(choices, "\" or \"")));
        return s;
    }

private:
    const json& m_value;
    std::string m_file;
    std::string m_path;
};

/// Calls \p f, turning an Error it throws into one at \p n (naming the file it was
/// about, such as an image, too).
template <typename F>
auto rethrow_at(const Node& n, F&& f) {
    try {
        return f();
    } catch (const Error& e) {
        n.fail(e.where().empty() ? e.message()
                                 : fmt::format("{}: {}", e.where(), e.message()));
    }
}

/// The number at \p n (a boolean is not one).
double number(const Node& n) {
    if (!n.value().is_number()) n.fail("expected a number");
    return n.value().get<double>();
}

/// The number at \p n, in [lo, hi].
double number_in(const Node& n, double lo, double hi) {
    const double v = number(n);
    if (!(v >= lo && v <= hi))
        n.fail(fmt::format("expected a number in [{:g}, {:g}]", lo, hi));
    return v;
}

/// The number at \p n, in (0, k_max_magnitude].
double positive(const Node& n) {
    const double v = number(n);
    if (!(v > 0 && v <= k_max_magnitude))
        n.fail(fmt::format("expected a number in (0, {:g}]", k_max_magnitude));
    return v;
}

/// The integer at \p n, in [lo, hi].
int integer_in(const Node& n, int lo, int hi) {
    const json& v = n.value();
    if (!v.is_number_integer() || v.get<long long>() < lo || v.get<long long>() > hi)
        n.fail(fmt::format("expected an integer in [{}, {}]", lo, hi));
    return v.get<int>();
}

/// The array at \p n, of \p lo to \p hi elements.
std::size_t array_size(const Node& n, std::size_t lo, std::size_t hi, const char* what) {
    if (!n.value().is_array()) n.fail("expected an array");
    const std::size_t size = n.value().size();
    if (size < lo || size > hi)
        n.fail(fmt::format("expected {} to {} {}, got {}", lo, hi, what, size));
    return size;
}

/// The number at \p n, of magnitude at most k_max_magnitude.
double coordinate(const Node& n) {
    const double v = number(n);
    return detail::bounded(v, fmt::format("{:g}", v), n.where());
}

/// The 3 numbers at \p n, each a coordinate.
Eigen::Vector3d triple(const Node& n) {
    if (!n.value().is_array() || n.value().size() != 3) n.fail("expected 3 numbers");
    Eigen::Vector3d v;
    for (std::size_t i = 0; i < 3; ++i) v[Eigen::Index(i)] = coordinate(n.element(i));
    return v;
}

/// A non-zero vector at \p n.
Eigen::Vector3d nonzero_vector(const Node& n) {
    const Eigen::Vector3d v = triple(n);
    if (!(v.norm() > 0)) n.fail("expected a non-zero vector");
    return v;
}

/// An RGB light value at \p n: 3 numbers in [0, k_max_magnitude], not all 0.
RGB colour(const Node& n) {
    if (!n.value().is_array() || n.value().size() != 3) n.fail("expected 3 numbers");
    std::array<double, 3> c{};
    for (std::size_t i = 0; i < 3; ++i)
        c[i] = number_in(n.element(i), 0, k_max_magnitude);
    if (c[0] == 0 && c[1] == 0 && c[2] == 0)
        n.fail("expected a colour that is not black");
    return RGB(Float(c[0]), Float(c[1]), Float(c[2]));
}

Point3<float> to_point(const Eigen::Vector3d& v) {
    return {float(v.x()), float(v.y()), float(v.z())};
}

// ---- The thread

/// A "straight" thread: inverse::straight_thread_curves.
void read_straight_thread(const Node& n, inverse::Capture& capture) {
    n.allow({"type", "start", "end", "radius", "plies", "ply_radius", "pitch"});
    const Eigen::Vector3d start = triple(n["start"]), end = triple(n["end"]);
    inverse::StraightThread t;
    t.start = {start.x(), start.y(), start.z()};
    t.end = {end.x(), end.y(), end.z()};
    t.thread_radius = positive(n["radius"]);
    if (n.has("plies")) t.plies = integer_in(n["plies"], 1, 16);
    if (n.has("ply_radius"))
        t.ply_radius = number_in(n["ply_radius"], 0, t.thread_radius);
    if (n.has("pitch")) t.pitch = number(n["pitch"]);
    if (!(t.pitch != 0 && std::abs(t.pitch) < 1e6))
        n["pitch"].fail("expected a non-zero number in (-1e6, 1e6)");
    if (start == end) n["end"].fail("expected a point other than start");
    try {
        capture.thread = inverse::straight_thread_curves(t);
    } catch (const Error& e) {
        n.fail(e.message());
    }
    capture.thread_radius = t.thread_radius;
}

/// A "curves" thread: read_curve_file.
void read_curves_thread(const Node& n, const fs::path& dir, inverse::Capture& capture) {
    n.allow({"type", "filename", "basis", "radius"});
    const fs::path file = dir / n.text("filename");
    const render::CurveBasis basis = n.choice("basis", {"bspline", "linear"}) == "bspline"
                                         ? render::CurveBasis::Bspline
                                         : render::CurveBasis::Linear;
    capture.thread_radius = positive(n["radius"]);
    capture.thread =
        rethrow_at(n["filename"], [&] { return read_curve_file(file, basis); });
}

void read_thread(const Node& n, const fs::path& dir, inverse::Capture& capture) {
    n.require_object();
    const std::string type = n.text("type");
    if (type == "straight") return read_straight_thread(n, capture);
    if (type == "curves") return read_curves_thread(n, dir, capture);
    n["type"].fail("expected \"straight\" or \"curves\"");
}

// ---- Photos

/// The camera at \p n, whose film is \p image's size.
render::CameraDesc read_camera(const Node& n, const render::Image& image) {
    n.allow({"fov", "fov_axis", "filter", "origin", "target", "up", "to_world"});
    render::CameraDesc c;
    c.fov_deg = number(n["fov"]);
    if (!(c.fov_deg > 0 && c.fov_deg < 180))
        n["fov"].fail("expected a number in (0, 180)");
    c.fov_along_x = n.choice("fov_axis", {"x", "y"}) == "x";
    c.filter = n.choice("filter", {"gaussian", "box"}) == "box"
                   ? render::PixelFilter::Box
                   : render::PixelFilter::Gaussian;
    c.width = image.width;
    c.height = image.height;
    if (!n.has("to_world")) {
        const Eigen::Vector3d origin = triple(n["origin"]), target = triple(n["target"]);
        const Eigen::Vector3d up =
            n.has("up") ? triple(n["up"]) : Eigen::Vector3d::Zero();
        c.to_world = rethrow_at(n, [&] { return render::look_at(origin, target, up); });
        return c;
    }
    if (n.has("origin") || n.has("target") || n.has("up"))
        n.fail("give origin, target and up, or to_world, not both");
    const Node m = n["to_world"];
    if (!m.value().is_array() || m.value().size() != 16)
        m.fail("expected 16 numbers (row-major)");
    for (std::size_t i = 0; i < 16; ++i)
        c.to_world(Eigen::Index(i / 4), Eigen::Index(i % 4)) = coordinate(m.element(i));
    if (!is_camera_transform(c.to_world))
        m.fail("expected a last row 0 0 0 1 and an invertible 3x3 part");
    return c;
}

/// An area light: a rectangle of size w x h around center, facing normal, its height
/// along up (Mitsuba's look_at frame from center along normal).
render::Shape read_area_light(const Node& n) {
    n.allow({"type", "center", "normal", "size", "up", "radiance"});
    const Eigen::Vector3d center = triple(n["center"]);
    const Eigen::Vector3d normal = nonzero_vector(n["normal"]);
    const Node size = n["size"];
    if (!size.value().is_array() || size.value().size() != 2)
        size.fail("expected 2 numbers (width, height)");
    const double half_w = positive(size.element(0)) / 2,
                 half_h = positive(size.element(1)) / 2;
    const Eigen::Vector3d up =
        n.has("up") ? nonzero_vector(n["up"]) : Eigen::Vector3d::Zero();
    if (n.has("up") && up.normalized().cross(normal.normalized()).norm() <= 1e-9)
        n["up"].fail("expected a vector not parallel to normal");
    const Eigen::Matrix4d frame = render::look_at(Eigen::Vector3d::Zero(), normal, up);
    render::TriangleMesh mesh;
    for (const auto& [x, y] : k_corners)
        mesh.positions.push_back(to_point(center + frame.block<3, 1>(0, 0) * (x * half_w)
                                          + frame.block<3, 1>(0, 1) * (y * half_h)));
    mesh.triangles = k_rectangle_triangles;
    render::Shape shape;
    shape.geometry = std::move(mesh);
    shape.material = 0;
    shape.emitted = colour(n["radiance"]);
    return shape;
}

/// One light of \p photo: an area light becomes an emitter, the others lights.
void read_light(const Node& n, inverse::Photo& photo) {
    n.require_object();
    const std::string type = n.text("type");
    if (type == "point") {
        n.allow({"type", "position", "intensity"});
        photo.lights.push_back(
            render::PointLight{to_point(triple(n["position"])), colour(n["intensity"])});
    } else if (type == "directional") {
        n.allow({"type", "direction", "irradiance"});
        const Eigen::Vector3d d = nonzero_vector(n["direction"]).normalized();
        photo.lights.push_back(render::DirectionalLight{
            {Float(d.x()), Float(d.y()), Float(d.z())}, colour(n["irradiance"])});
    } else if (type == "area") {
        photo.emitters.push_back(read_area_light(n));
    } else if (type == "constant") {
        n.allow({"type", "radiance"});
        photo.lights.push_back(render::ConstantLight{colour(n["radiance"])});
    } else {
        n["type"].fail("expected \"point\", \"directional\", \"area\" or \"constant\"");
    }
}

/// The image at path \p file (field \p n), exposed by \p stops, within the size limit.
render::Image read_photo_image(const Node& n, const fs::path& file, double stops) {
    render::Image image = rethrow_at(n, [&] { return read_image(file, stops); });
    if (image.width > k_max_capture_image_side || image.height > k_max_capture_image_side)
        n.fail(fmt::format("the image is {} x {} pixels; at most {} per side",
                           image.width, image.height, k_max_capture_image_side));
    if (!all_finite(image)) n.fail("the file has NaN or infinite pixels");
    return image;
}

inverse::Photo read_photo(const Node& n, const fs::path& dir) {
    n.allow({"name", "image", "exposure", "mask", "camera", "lights"});
    inverse::Photo p;
    p.name = n.text("name");
    if (!is_photo_name(p.name)) n["name"].fail(k_photo_name_rule);
    const double stops = n.has("exposure") ? number_in(n["exposure"], -64, 64) : 0;
    p.image = read_photo_image(n["image"], dir / n.text("image"), stops);
    if (n.has("mask")) {
        const render::Image mask = read_photo_image(n["mask"], dir / n.text("mask"), 0);
        if (mask.width != p.image.width || mask.height != p.image.height)
            n["mask"].fail(fmt::format("the mask is {} x {} pixels, the image {} x {}",
                                       mask.width, mask.height, p.image.width,
                                       p.image.height));
        p.mask = binarised(mask);
    }
    p.camera = read_camera(n["camera"], p.image);
    const Node lights = n["lights"];
    const std::size_t count = array_size(lights, 1, k_max_capture_lights, "lights");
    for (std::size_t i = 0; i < count; ++i) read_light(lights.element(i), p);
    return p;
}

void read_photos(const Node& n, const fs::path& dir, inverse::Capture& capture) {
    const std::size_t count = array_size(n, 1, k_max_capture_photos, "photos");
    std::map<std::string, std::size_t> first;
    for (std::size_t i = 0; i < count; ++i) {
        capture.photos.push_back(read_photo(n.element(i), dir));
        const auto [it, fresh] = first.emplace(capture.photos.back().name, i);
        if (!fresh)
            n.element(i)["name"].fail(
                fmt::format("photos[{}] has the same name", it->second));
    }
}

// ---------------------------------------------------------------------------------------
// Writing

template <typename V>
ordered_json xyz(const V& v) {
    return {shortest(v.x), shortest(v.y), shortest(v.z)};
}

ordered_json xyz(const Eigen::Vector3d& v) {
    return {shortest(float(v.x())), shortest(float(v.y())), shortest(float(v.z()))};
}

ordered_json rgb(const RGB& c) {
    return {shortest(c[0]), shortest(c[1]), shortest(c[2])};
}

ordered_json camera_json(const render::CameraDesc& c) {
    ordered_json m = ordered_json::array();
    for (int i = 0; i < 16; ++i) m.push_back(c.to_world(i / 4, i % 4));
    return {{"fov", c.fov_deg},
            {"fov_axis", c.fov_along_x ? "x" : "y"},
            {"filter", c.filter == render::PixelFilter::Box ? "box" : "gaussian"},
            {"to_world", m}};
}

/// A light (not an area light) in the schema; an environment map is an Error at file.
struct LightJson {
    const std::string& file;
    ordered_json operator()(const render::PointLight& l) const {
        return {{"type", "point"},
                {"position", xyz(l.position)},
                {"intensity", rgb(l.intensity)}};
    }
    ordered_json operator()(const render::DirectionalLight& l) const {
        return {{"type", "directional"},
                {"direction", xyz(l.direction)},
                {"irradiance", rgb(l.irradiance)}};
    }
    ordered_json operator()(const render::ConstantLight& l) const {
        return {{"type", "constant"}, {"radiance", rgb(l.radiance)}};
    }
    ordered_json operator()(const render::EnvMapLight&) const {
        throw Error("loom.capture/1 cannot hold an environment map", file);
    }
};

/// The corners of \p s when it is an area light as read_area_light makes them.
const std::vector<Point3<float>>* rectangle_corners(const render::Shape& s) {
    const auto* mesh = std::get_if<render::TriangleMesh>(&s.geometry);
    if (!mesh || !s.is_emitter() || s.material != 0 || s.fabric != -1
        || mesh->positions.size() != 4 || mesh->triangles != k_rectangle_triangles)
        return nullptr;
    return &mesh->positions;
}

/// The area light \p s (center, normal, size, up) in the schema.
ordered_json area_light_json(const render::Shape& s, const std::string& where) {
    const std::vector<Point3<float>>* corners = rectangle_corners(s);
    if (!corners)
        throw Error("an emitter is not a two-triangle rectangle of material 0", where);
    std::array<Eigen::Vector3d, 4> p;
    for (std::size_t i = 0; i < 4; ++i)
        p[i] = Eigen::Vector3d((*corners)[i].x, (*corners)[i].y, (*corners)[i].z);
    const Eigen::Vector3d x = p[1] - p[0], y = p[3] - p[0];
    const double w = x.norm(), h = y.norm();
    const double tolerance = 1e-5 * (w + h);
    if (!(w > 0 && h > 0) || (p[2] - p[1] - y).norm() > tolerance
        || std::abs(x.dot(y)) > tolerance * (w + h))
        throw Error("an emitter is not a rectangle", where);
    return {{"type", "area"},
            {"center", xyz(Eigen::Vector3d((p[0] + p[1] + p[2] + p[3]) / 4))},
            {"normal", xyz(Eigen::Vector3d(x.cross(y).normalized()))},
            {"size", {shortest(float(w)), shortest(float(h))}},
            {"up", xyz(Eigen::Vector3d(y / h))},
            {"radiance", rgb(s.emitted)}};
}

/// Throws unless \p p can be written and read back the same.
void check_photo(const inverse::Photo& p, const std::string& where) {
    const auto fail = [&](const std::string& what) {
        throw Error(fmt::format("photo '{}': {}", p.name, what), where);
    };
    const render::Image& image = p.image;
    if (image.width < 1 || image.height < 1 || image.width > k_max_capture_image_side
        || image.height > k_max_capture_image_side)
        fail(fmt::format("the image must be 1 to {} pixels per side",
                         k_max_capture_image_side));
    if (!all_finite(image)) fail("the image has NaN or infinite pixels");
    if (p.mask && (p.mask->width != image.width || p.mask->height != image.height))
        fail("the mask and the image differ in size");
    if (p.camera.width != image.width || p.camera.height != image.height)
        fail("the camera's film and the image differ in size");
    if (!(p.camera.fov_deg > 0 && p.camera.fov_deg < 180)) fail("fov is not in (0, 180)");
    if (!is_camera_transform(p.camera.to_world))
        fail("the camera's to_world is not finite and invertible with last row 0 0 0 1");
    if (p.lights.size() + p.emitters.size() < 1
        || p.lights.size() + p.emitters.size() > std::size_t(k_max_capture_lights))
        fail(fmt::format("a photo has 1 to {} lights", k_max_capture_lights));
}

/// Throws unless \p capture's photos can be written and read back the same.
void check_photos(const inverse::Capture& capture, const std::string& where) {
    if (capture.photos.empty()
        || capture.photos.size() > std::size_t(k_max_capture_photos))
        throw Error(fmt::format("a capture has 1 to {} photos", k_max_capture_photos),
                    where);
    std::map<std::string, int> seen;
    for (std::size_t i = 0; i < capture.photos.size(); ++i) {
        const inverse::Photo& p = capture.photos[i];
        if (!is_photo_name(p.name))
            throw Error(fmt::format("photo {}: {}", i, k_photo_name_rule), where);
        if (++seen[p.name] > 1)
            throw Error(fmt::format("two photos are named '{}'", p.name), where);
        check_photo(p, where);
    }
}

ordered_json photo_json(const inverse::Photo& p, const std::string& where) {
    ordered_json lights = ordered_json::array();
    for (const render::Light& l : p.lights)
        lights.push_back(std::visit(LightJson{where}, l));
    for (const render::Shape& s : p.emitters) lights.push_back(area_light_json(s, where));
    ordered_json j = {{"name", p.name}, {"image", p.name + ".exr"}, {"exposure", 0}};
    if (p.mask) j["mask"] = p.name + "_mask.png";
    j["camera"] = camera_json(p.camera);
    j["lights"] = std::move(lights);
    return j;
}

bool same_curves(const render::CurveSet& a, const render::CurveSet& b) {
    return a.basis == b.basis && a.points == b.points && a.radii == b.radii
           && a.strand_begin == b.strand_begin;
}

ordered_json straight_json(const inverse::StraightThread& t,
                           const inverse::Capture& capture, const std::string& where) {
    try {
        t.validate();
    } catch (const Error& e) {
        throw Error(e.message(), where);
    }
    if (capture.thread_radius != t.thread_radius
        || !same_curves(capture.thread, inverse::straight_thread_curves(t)))
        throw Error("the capture's thread is not the straight thread given", where);
    return {{"type", "straight"},
            {"start", {t.start.x, t.start.y, t.start.z}},
            {"end", {t.end.x, t.end.y, t.end.z}},
            {"radius", t.thread_radius},
            {"plies", t.plies},
            {"ply_radius", t.ply_radius},
            {"pitch", t.pitch}};
}

/// True when \p c has strands that read_curve_file reads back the same: each long
/// enough for its basis, with finite points and finite radii >= 0.
bool is_curve_file_content(const render::CurveSet& c) {
    const std::uint32_t min_points = c.basis == render::CurveBasis::Bspline ? 4 : 2;
    if (c.strand_begin.empty() || c.strand_begin[0] != 0
        || c.radii.size() != c.points.size())
        return false;
    for (std::size_t s = 0; s < c.strand_count(); ++s)
        if (c.strand_end(s) < c.strand_begin[s] + min_points) return false;
    const bool finite_points =
        std::all_of(c.points.begin(), c.points.end(), [](const Point3<float>& p) {
            return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
        });
    return finite_points && std::all_of(c.radii.begin(), c.radii.end(), [](float r) {
               return std::isfinite(r) && r >= 0;
           });
}

ordered_json curves_json(const fs::path& plies, const inverse::Capture& capture,
                         const std::string& where) {
    if (!is_curve_file_content(capture.thread))
        throw Error("the thread's strands are too short or not finite, or a radius < 0",
                    where);
    if (!(capture.thread_radius > 0))
        throw Error("the thread radius must be positive", where);
    return {{"type", "curves"},
            {"filename", plies.filename().string()},
            {"basis",
             capture.thread.basis == render::CurveBasis::Bspline ? "bspline" : "linear"},
            {"radius", capture.thread_radius}};
}

/// Mitsuba curve text: `x y z radius` per control point, an empty line after a strand.
std::string curve_text(const render::CurveSet& c) {
    std::string text;
    for (std::size_t s = 0; s < c.strand_count(); ++s) {
        for (std::uint32_t i = c.strand_begin[s]; i < c.strand_end(s); ++i)
            text += fmt::format("{} {} {} {}\n", c.points[i].x, c.points[i].y,
                                c.points[i].z, c.radii[i]);
        text += "\n";
    }
    return text;
}

/// True when no number in \p j is NaN or infinite.
bool all_numbers_finite(const ordered_json& j) {
    if (j.is_number_float()) return std::isfinite(j.get<double>());
    return !j.is_structured() || std::all_of(j.begin(), j.end(), all_numbers_finite);
}

}  // namespace

inverse::Capture read_capture_file(const fs::path& path) {
    const json doc = read_json_document(path, {"loom.capture/1"});
    const Node root(doc, path.string(), "");
    root.allow({"schema", "units", "thread", "photos"});
    root.choice("units", {"mm"});
    inverse::Capture capture;
    const fs::path dir = path.parent_path();
    read_thread(root["thread"], dir, capture);
    read_photos(root["photos"], dir, capture);
    return capture;
}

void write_capture_file(const fs::path& path, const inverse::Capture& capture,
                        const std::optional<inverse::StraightThread>& straight) {
    const std::string where = path.string();
    check_photos(capture, where);
    const fs::path dir = path.parent_path();
    const fs::path plies = dir / (path.stem().string() + "_plies.txt");
    ordered_json doc = {{"schema", "loom.capture/1"}, {"units", "mm"}};
    doc["thread"] = straight ? straight_json(*straight, capture, where)
                             : curves_json(plies, capture, where);
    doc["photos"] = ordered_json::array();
    for (const inverse::Photo& p : capture.photos)
        doc["photos"].push_back(photo_json(p, where));
    if (!all_numbers_finite(doc))
        throw Error("the capture holds NaN or infinite numbers", where);

    std::error_code ec;
    if (!dir.empty()) fs::create_directories(dir, ec);
    if (ec) throw Error("cannot create the directory", dir.string());
    for (const inverse::Photo& p : capture.photos) {
        write_image(dir / (p.name + ".exr"), p.image);
        if (p.mask) write_image(dir / (p.name + "_mask.png"), binarised(*p.mask));
    }
    if (!straight) write_file_atomic(plies, curve_text(capture.thread));
    write_file_atomic(path, doc.dump(2) + "\n");
}

}  // namespace loom::io
