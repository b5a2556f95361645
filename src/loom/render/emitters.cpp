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
}

std::optional<EmitterSample> Emitters::sample(const Point3f& p, float u_select,
                                              Point2f u) const {
    if (m_count == 0) return std::nullopt;
    const int i = std::min(int(u_select * float(m_count)), m_count - 1);
    const float select = 1.0f / float(m_count);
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
    for (int i : m_lights) {
        const Light& light = m_scene.lights[std::size_t(i)];
        if (std::holds_alternative<ConstantLight>(light))
            pdf += uniform_sphere_pdf<float>();
        if (const auto* e = std::get_if<EnvMapLight>(&light)) pdf += e->pdf(direction);
    }
    return pdf / float(m_count);
}

float Emitters::area_pdf(int shape, const Point3f& p, const Point3f& q,
                         const Vec3f& n) const {
    const int a = m_area_of_shape[std::size_t(shape)];
    if (a < 0) return 0;
    const Vec3f d = q - p;
    const float d2 = length_squared(d);
    const float cos_l = std::abs(dot(normalize(d), n));
    if (!(cos_l > 0)) return 0;
    return d2 / (cos_l * m_areas[std::size_t(a)].area * float(m_count));
}

}  // namespace loom::render
