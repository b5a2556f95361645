#include <algorithm>
#include <cmath>

#include <loom/core/error.h>
#include <loom/math/sampling.h>
#include <loom/render/emitters.h>

namespace loom::render {

namespace {

Point3f to_point(const Point3<float>& p) {
    return {p.x, p.y, p.z};
}

float triangle_area(const TriangleMesh& m, std::uint32_t t) {
    const auto& tri = m.triangles[t];
    const Vec3f e1 = to_point(m.positions[tri[1]]) - to_point(m.positions[tri[0]]);
    const Vec3f e2 = to_point(m.positions[tri[2]]) - to_point(m.positions[tri[0]]);
    return 0.5f * length(cross(e1, e2));
}

/// A sphere around the shapes that receive light (those that do not emit; all of them
/// if every shape emits): centre and radius, the unit sphere at 0 if there are none.
struct Bounds {
    Point3f centre;
    float radius = 1;
};

Bounds receivers(const Scene& scene) {
    const float inf = float(Infinity);
    Point3f lo(inf, inf, inf), hi(-inf, -inf, -inf);
    auto grow = [&](const Point3<float>& p, float r) {
        lo = Point3f(std::min(lo.x, p.x - r), std::min(lo.y, p.y - r),
                     std::min(lo.z, p.z - r));
        hi = Point3f(std::max(hi.x, p.x + r), std::max(hi.y, p.y + r),
                     std::max(hi.z, p.z + r));
    };
    bool any_receiver = false;
    for (const Shape& s : scene.shapes) any_receiver = any_receiver || !s.is_emitter();
    for (const Shape& s : scene.shapes) {
        if (any_receiver && s.is_emitter()) continue;
        if (const auto* m = std::get_if<TriangleMesh>(&s.geometry))
            for (const auto& p : m->positions) grow(p, 0);
        else if (const auto* c = std::get_if<CurveSet>(&s.geometry))
            for (std::size_t i = 0; i < c->points.size(); ++i)
                grow(c->points[i], c->radii[i]);
        else if (const auto* sp = std::get_if<Sphere>(&s.geometry))
            grow(sp->center, sp->radius);
    }
    if (!(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z)) return {Point3f(0, 0, 0), 1};
    const float r = 0.5f * length(hi - lo);
    return {lo + (hi - lo) * 0.5f, std::isfinite(r) && r > 0 ? r : 1.0f};
}

/// The solid angle of sphere \p b seen from \p p (2 pi from inside: half of what leaves
/// a point there meets the receivers, about).
double solid_angle(const Bounds& b, const Point3f& p) {
    const double d2 = double(length_squared(p - b.centre)),
                 r2 = double(b.radius) * b.radius;
    if (d2 <= r2) return 2 * Pi;
    return 2 * Pi * (1 - std::sqrt(1 - r2 / d2));
}

/// The mean luminance of an environment map over the sphere (a 64 x 32 grid of
/// directions, each weighted by its solid angle).
float mean_luminance(const EnvMapLight& light) {
    double sum = 0, weight = 0;
    for (int j = 0; j < 32; ++j) {
        const double theta = Pi * (j + 0.5) / 32, st = std::sin(theta);
        for (int i = 0; i < 64; ++i) {
            const double phi = 2 * Pi * (i + 0.5) / 64;
            const Vec3f d(float(st * std::cos(phi)), float(st * std::sin(phi)),
                          float(std::cos(theta)));
            sum += st * double(luminance(light.radiance(d)));
            weight += st;
        }
    }
    return float(sum / weight);
}

}  // namespace

Vec3f triangle_normal(const TriangleMesh& m, std::uint32_t t) {
    const auto& tri = m.triangles[t];
    const Vec3f e1 = to_point(m.positions[tri[1]]) - to_point(m.positions[tri[0]]);
    const Vec3f e2 = to_point(m.positions[tri[2]]) - to_point(m.positions[tri[0]]);
    return normalize(cross(e1, e2));
}

Emitters::Emitters(const Scene& scene)
    : m_scene(scene), m_area_of_shape(scene.shapes.size(), -1) {
    for (std::size_t i = 0; i < scene.lights.size(); ++i) m_lights.push_back(int(i));
    for (std::size_t s = 0; s < scene.shapes.size(); ++s) {
        if (!scene.shapes[s].is_emitter()) continue;
        const auto* mesh = std::get_if<TriangleMesh>(&scene.shapes[s].geometry);
        require(mesh != nullptr, "only triangle meshes can be area emitters", "emitter");
        AreaEmitter a{int(s), {0.0f}, 0};
        for (std::uint32_t t = 0; t < mesh->triangles.size(); ++t)
            a.cdf.push_back(a.cdf.back() + triangle_area(*mesh, t));
        a.area = a.cdf.back();
        if (!(a.area > 0)) continue;
        m_area_of_shape[s] = int(m_areas.size());
        m_areas.push_back(std::move(a));
    }
    m_count = int(m_lights.size() + m_areas.size());

    // Each emitter's power into the sphere around the receiving shapes, for choosing
    // among them.
    const Bounds b = receivers(scene);
    const double disc = Pi * double(b.radius) * b.radius;
    std::vector<double> power;
    for (int i : m_lights)
        power.push_back(std::visit(
            [&](const auto& light) -> double {
                using T = std::decay_t<decltype(light)>;
                if constexpr (std::is_same_v<T, PointLight>)
                    return solid_angle(b, to_point(light.position))
                           * luminance(light.intensity);
                else if constexpr (std::is_same_v<T, DirectionalLight>)
                    return disc * luminance(light.irradiance);
                else if constexpr (std::is_same_v<T, ConstantLight>)
                    return 4 * Pi * disc * luminance(light.radiance);
                else
                    return 4 * Pi * disc * mean_luminance(light);
            },
            scene.lights[std::size_t(i)]));
    // An emitting triangle sends L A cos into the solid angle of the sphere, about.
    for (const AreaEmitter& a : m_areas) {
        const auto& mesh =
            std::get<TriangleMesh>(scene.shapes[std::size_t(a.shape)].geometry);
        double w = 0;
        for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
            const auto& tri = mesh.triangles[t];
            const Point3f centroid =
                to_point(mesh.positions[tri[0]])
                + ((to_point(mesh.positions[tri[1]]) - to_point(mesh.positions[tri[0]]))
                   + (to_point(mesh.positions[tri[2]])
                      - to_point(mesh.positions[tri[0]])))
                      * (1.0f / 3);
            const Vec3f towards = b.centre - centroid;
            const float d = length(towards);
            const double facing =
                d <= b.radius
                    ? 0.5
                    : std::max(0.0f, dot(triangle_normal(mesh, t), towards) / d);
            w += double(triangle_area(mesh, t)) * facing * solid_angle(b, centroid);
        }
        power.push_back(w * luminance(scene.shapes[std::size_t(a.shape)].emitted));
    }
    double total = 0;
    for (double& w : power) total += (w = std::isfinite(w) && w > 0 ? w : 0);
    m_cdf.push_back(0);
    for (double w : power) {
        m_select.push_back(float(total > 0 ? w / total : 1.0 / double(m_count)));
        m_cdf.push_back(m_cdf.back() + m_select.back());
    }
}

std::optional<EmitterSample> Emitters::sample(const Point3f& p, float u_select,
                                              Point2f u) const {
    if (m_count == 0) return std::nullopt;
    int i = int(std::upper_bound(m_cdf.begin() + 1, m_cdf.end() - 1, u_select)
                - (m_cdf.begin() + 1));
    while (m_select[std::size_t(i)] == 0 && i > 0) --i;  // rounding: never a black one
    const float select = m_select[std::size_t(i)];
    if (!(select > 0)) return std::nullopt;
    if (i < int(m_lights.size())) {
        return std::visit(
            [&](const auto& light) -> std::optional<EmitterSample> {
                using T = std::decay_t<decltype(light)>;
                if constexpr (std::is_same_v<T, PointLight>) {
                    const Vec3f d = to_point(light.position) - p;
                    const float d2 = length_squared(d);
                    if (!(d2 > 0)) return std::nullopt;
                    const float dist = std::sqrt(d2);
                    return EmitterSample{d / dist, light.intensity / (d2 * select), dist,
                                         0, true};
                } else if constexpr (std::is_same_v<T, DirectionalLight>) {
                    return EmitterSample{-light.direction, light.irradiance / select,
                                         float(Infinity), 0, true};
                } else if constexpr (std::is_same_v<T, ConstantLight>) {
                    return EmitterSample{sample_uniform_sphere(u), light.radiance,
                                         float(Infinity),
                                         select * uniform_sphere_pdf<float>(), false};
                } else {
                    float pdf = 0;
                    const Vec3f d = light.sample(u, &pdf);
                    if (!(pdf > 0)) return std::nullopt;
                    return EmitterSample{d, light.radiance(d), float(Infinity),
                                         select * pdf, false};
                }
            },
            m_scene.lights[std::size_t(m_lights[std::size_t(i)])]);
    }
    const AreaEmitter& a = m_areas[std::size_t(i) - m_lights.size()];
    const auto& mesh =
        std::get<TriangleMesh>(m_scene.shapes[std::size_t(a.shape)].geometry);
    // A triangle by area (u.x reused), then a uniform point on it.
    const float target = u.x * a.area;
    std::size_t t = std::size_t(std::upper_bound(a.cdf.begin() + 1, a.cdf.end(), target)
                                - (a.cdf.begin() + 1));
    t = std::min(t, mesh.triangles.size() - 1);
    const float width = a.cdf[t + 1] - a.cdf[t];
    const float ux =
        width > 0 ? std::clamp((target - a.cdf[t]) / width, 0.0f, 1.0f) : 0.5f;
    const float su = std::sqrt(ux), b0 = 1 - su, b1 = u.y * su;
    const auto& tri = mesh.triangles[t];
    const Point3f q0 = to_point(mesh.positions[tri[0]]);
    const Point3f q = q0 + (to_point(mesh.positions[tri[1]]) - q0) * b1
                      + (to_point(mesh.positions[tri[2]]) - q0) * (1 - b0 - b1);
    const Vec3f n = triangle_normal(mesh, std::uint32_t(t));
    const Vec3f d = q - p;
    const float d2 = length_squared(d);
    if (!(d2 > 0)) return std::nullopt;
    const float dist = std::sqrt(d2);
    const Vec3f wi = d / dist;
    const float cos_l = -dot(wi, n);
    if (cos_l <= 0) return std::nullopt;  // the back of a one-sided emitter
    return EmitterSample{wi, m_scene.shapes[std::size_t(a.shape)].emitted, dist,
                         select * d2 / (cos_l * a.area), false};
}

RGB Emitters::environment(const Vec3f& direction) const {
    RGB l(0);
    for (int i : m_lights) {
        const Light& light = m_scene.lights[std::size_t(i)];
        if (const auto* c = std::get_if<ConstantLight>(&light)) l += c->radiance;
        if (const auto* e = std::get_if<EnvMapLight>(&light)) l += e->radiance(direction);
    }
    return l;
}

float Emitters::environment_pdf(const Vec3f& direction) const {
    if (m_count == 0) return 0;
    float pdf = 0;
    for (std::size_t k = 0; k < m_lights.size(); ++k) {
        const Light& light = m_scene.lights[std::size_t(m_lights[k])];
        if (std::holds_alternative<ConstantLight>(light))
            pdf += m_select[k] * uniform_sphere_pdf<float>();
        if (const auto* e = std::get_if<EnvMapLight>(&light))
            pdf += m_select[k] * e->pdf(direction);
    }
    return pdf;
}

float Emitters::area_pdf(int shape, const Point3f& p, const Point3f& q,
                         const Vec3f& n) const {
    const int a = m_area_of_shape[std::size_t(shape)];
    if (a < 0) return 0;
    const Vec3f d = q - p;
    const float d2 = length_squared(d);
    const float cos_l = std::abs(dot(normalize(d), n));
    if (!(cos_l > 0)) return 0;
    return m_select[m_lights.size() + std::size_t(a)] * d2
           / (cos_l * m_areas[std::size_t(a)].area);
}

}  // namespace loom::render
