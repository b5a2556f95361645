#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include <loom/core/error.h>
#include <loom/render/light.h>

namespace loom::render {

namespace {

/// The index i with cdf[i] <= u * cdf.back() < cdf[i + 1], and u rescaled into [0, 1).
int sample_cdf(const float* cdf, int n, float& u) {
    const float target = u * cdf[n];
    int i = int(std::upper_bound(cdf + 1, cdf + n + 1, target) - (cdf + 1));
    i = std::clamp(i, 0, n - 1);
    // Skip zero-weight cells the search may land on at their boundary.
    while (i < n - 1 && cdf[i + 1] <= cdf[i]) ++i;
    const float width = cdf[i + 1] - cdf[i];
    u = width > 0 ? std::clamp((target - cdf[i]) / width, 0.0f, 0x1.fffffep-1f) : 0.5f;
    return i;
}

}  // namespace

EnvMapLight::EnvMapLight(Image image, const Eigen::Matrix3d& to_world, float scale)
    : m_image(std::move(image)),
      m_to_world(to_world.cast<float>()),
      m_to_local(to_world.inverse().cast<float>()),
      m_scale(scale) {
    require(m_image.width >= 1 && m_image.height >= 1, "an environment map needs pixels",
            "envmap");
    const int w = m_image.width, h = m_image.height;
    m_weight.resize(std::size_t(w) * std::size_t(h));
    m_column_cdf.assign(std::size_t(w + 1) * std::size_t(h), 0.0f);
    m_row_cdf.assign(std::size_t(h) + 1, 0.0f);
    for (int y = 0; y < h; ++y) {
        const float sin_theta = std::sin(float(Pi) * (float(y) + 0.5f) / float(h));
        float* cdf = &m_column_cdf[std::size_t(y) * std::size_t(w + 1)];
        for (int x = 0; x < w; ++x) {
            const float lum = std::max(0.0f, luminance(m_image(x, y)));
            float& weight = m_weight[std::size_t(y) * std::size_t(w) + std::size_t(x)];
            weight = std::isfinite(lum) ? lum * sin_theta : 0.0f;
            cdf[x + 1] = cdf[x] + weight;
        }
        m_row_cdf[std::size_t(y) + 1] = m_row_cdf[std::size_t(y)] + cdf[w];
    }
    m_total = m_row_cdf.back();
}

Point2f EnvMapLight::to_uv(const Vec3f& world) const {
    const Eigen::Vector3f d = m_to_local * Eigen::Vector3f(world.x, world.y, world.z);
    float u = std::atan2(d.x(), -d.z()) * float(Inv2Pi);
    if (u < 0) u += 1;
    const float v = std::acos(std::clamp(d.y() / d.norm(), -1.0f, 1.0f)) * float(InvPi);
    return {u, v};
}

RGB EnvMapLight::radiance(const Vec3f& direction) const {
    const Point2f uv = to_uv(direction);
    const int x = std::min(int(uv.x * float(m_image.width)), m_image.width - 1);
    const int y = std::min(int(uv.y * float(m_image.height)), m_image.height - 1);
    const auto& p = m_image(x, y);
    return RGB(p[0], p[1], p[2]) * m_scale;
}

Vec3f EnvMapLight::sample(Point2f u, float* pdf) const {
    if (!(m_total > 0)) {
        *pdf = 0;
        return {0, 0, 1};
    }
    const int w = m_image.width, h = m_image.height;
    float uy = u.y, ux = u.x;
    const int y = sample_cdf(m_row_cdf.data(), h, uy);
    const int x = sample_cdf(&m_column_cdf[std::size_t(y) * std::size_t(w + 1)], w, ux);
    const float phi = 2 * float(Pi) * (float(x) + ux) / float(w);
    const float theta = float(Pi) * (float(y) + uy) / float(h);
    const float sin_theta = std::sin(theta);
    // Inverse of to_uv: u = atan2(d.x, -d.z) / 2 pi, v = acos(d.y) / pi.
    const Eigen::Vector3f local(sin_theta * std::sin(phi), std::cos(theta),
                                -sin_theta * std::cos(phi));
    const Eigen::Vector3f d = (m_to_world * local).normalized();
    const float weight = m_weight[std::size_t(y) * std::size_t(w) + std::size_t(x)];
    *pdf = sin_theta > 0 ? weight / m_total * float(w) * float(h)
                               / (2 * float(Pi) * float(Pi) * sin_theta)
                         : 0.0f;
    return {d.x(), d.y(), d.z()};
}

float EnvMapLight::pdf(const Vec3f& direction) const {
    if (!(m_total > 0)) return 0;
    const Point2f uv = to_uv(direction);
    const int w = m_image.width, h = m_image.height;
    const int x = std::min(int(uv.x * float(w)), w - 1);
    const int y = std::min(int(uv.y * float(h)), h - 1);
    // sin(theta) from the direction itself: acos loses it near the poles.
    const Eigen::Vector3f d =
        (m_to_local * Eigen::Vector3f(direction.x, direction.y, direction.z))
            .normalized();
    const float sin_theta = std::hypot(d.x(), d.z());
    if (!(sin_theta > 0)) return 0;
    return m_weight[std::size_t(y) * std::size_t(w) + std::size_t(x)] / m_total * float(w)
           * float(h) / (2 * float(Pi) * float(Pi) * sin_theta);
}

}  // namespace loom::render
