#include <cmath>

#include <loom/math/fresnel.h>
#include <loom/math/sampling.h>
#include <loom/render/surface_bsdf.h>

namespace loom::render {

namespace {

Vec3f reflect(const Vec3f& w, const Vec3f& m) {
    return m * (2 * dot(w, m)) - w;
}

}  // namespace

RGB Diffuse::eval(const Vec3f& wo, const Vec3f& wi) const {
    if (wo.z <= 0 || wi.z <= 0) return RGB(0);
    return reflectance * float(InvPi * wi.z);
}

float Diffuse::pdf(const Vec3f& wo, const Vec3f& wi) const {
    return wo.z <= 0 ? 0.0f : cosine_hemisphere_pdf(wi.z);
}

std::optional<SurfaceSample> Diffuse::sample(const Vec3f& wo, float, Point2f u) const {
    if (wo.z <= 0) return std::nullopt;
    Vec3f wi = sample_cosine_hemisphere(u);
    if (wi.z <= 0) return std::nullopt;
    return SurfaceSample{wi, reflectance, cosine_hemisphere_pdf(wi.z), false};
}

std::optional<SurfaceSample> Dielectric::sample(const Vec3f& wo, float uc,
                                                Point2f) const {
    const float f = fresnel_dielectric(wo.z, eta);
    if (uc < f) return SurfaceSample{{-wo.x, -wo.y, wo.z}, RGB(1), f, true};
    // Refraction: etap is the index on wi's side over wo's.
    const bool outside = wo.z > 0;
    const float etap = outside ? eta : 1 / eta, cos_o = std::abs(wo.z);
    const float sin2_t = (1 - cos_o * cos_o) / (etap * etap);
    if (sin2_t >= 1) return std::nullopt;  // total internal reflection has f = 1
    const float cos_t = std::sqrt(1 - sin2_t);
    const Vec3f n(0, 0, outside ? 1.0f : -1.0f);
    Vec3f wi = -wo / etap + n * (cos_o / etap - cos_t);
    // Radiance is compressed into the denser medium by etap^2 (Veach 1997, sec. 5.2).
    return SurfaceSample{normalize(wi), RGB(1 / (etap * etap)), 1 - f, true};
}

float fresnel_conductor(float cos_theta, float eta, float k) {
    const float c = std::clamp(cos_theta, 0.0f, 1.0f), c2 = c * c, s2 = 1 - c2;
    const float t = eta * eta - k * k - s2;
    const float a2b2 = std::sqrt(t * t + 4 * eta * eta * k * k);
    const float a = std::sqrt(std::max(0.0f, 0.5f * (a2b2 + t)));
    const float rs = (a2b2 - 2 * a * c + c2) / (a2b2 + 2 * a * c + c2);
    const float rp = rs * (a2b2 * c2 - 2 * a * c * s2 + s2 * s2)
                     / (a2b2 * c2 + 2 * a * c * s2 + s2 * s2);
    return 0.5f * (rs + rp);
}

RGB Conductor::fresnel(float cos_theta) const {
    RGB f;
    for (int i = 0; i < 3; ++i) f[i] = fresnel_conductor(cos_theta, eta[i], k[i]);
    return f * specular;
}

RGB Conductor::eval(const Vec3f& wo, const Vec3f& wi) const {
    if (alpha == 0 || wo.z <= 0 || wi.z <= 0) return RGB(0);
    const GgxDistribution<float> ggx(alpha);
    const Vec3f m = normalize(wo + wi);
    return fresnel(dot(wo, m)) * (ggx.d(m) * ggx.g1(wo) * ggx.g1(wi) / (4 * wo.z));
}

float Conductor::pdf(const Vec3f& wo, const Vec3f& wi) const {
    if (alpha == 0 || wo.z <= 0 || wi.z <= 0) return 0;
    const GgxDistribution<float> ggx(alpha);
    const Vec3f m = normalize(wo + wi);
    return ggx.pdf_visible(wo, m) / (4 * dot(wo, m));
}

std::optional<SurfaceSample> Conductor::sample(const Vec3f& wo, float, Point2f u) const {
    if (wo.z <= 0) return std::nullopt;
    if (alpha == 0) return SurfaceSample{{-wo.x, -wo.y, wo.z}, fresnel(wo.z), 1, true};
    const GgxDistribution<float> ggx(alpha);
    const Vec3f m = ggx.sample_visible(wo, u.x, u.y);
    const Vec3f wi = reflect(wo, m);
    if (wi.z <= 0) return std::nullopt;
    // f cos / pdf = F G1(wi) for visible-normal sampling.
    return SurfaceSample{wi, fresnel(dot(wo, m)) * ggx.g1(wi),
                         ggx.pdf_visible(wo, m) / (4 * dot(wo, m)), false};
}

}  // namespace loom::render
