#include <vector>

#include <gtest/gtest.h>

#include <loom/core/rng.h>
#include <loom/fiber/fiber_frame.h>
#include <loom/fiber/lobes.h>
#include <loom/math/sampling.h>

namespace loom::fiber {

using V = Vec3<double>;

namespace {
V random_direction(Rng& rng) {
    return sample_uniform_sphere(
        Point2<double>{rng.uniform_double(), rng.uniform_double()});
}
/// A random fiber frame: tangent and a normal orthogonal to it.
std::pair<V, V> random_tangent_normal(Rng& rng) {
    V t = random_direction(rng);
    V n = normalize(cross(t, random_direction(rng)));
    return {t, n};
}
}  // namespace

// The prose of fiber_frame.h, checked clause by clause.
TEST(FiberFrame, DirectionsAlongTheFiberHaveThetaPlusMinus90) {
    Rng rng(1, 0);
    for (int i = 0; i < 50; ++i) {
        auto [t, n] = random_tangent_normal(rng);
        FiberFrame<double> f(t, n);
        EXPECT_NEAR(theta(f.to_local(t)), Pi / 2, 1e-6);
        EXPECT_NEAR(theta(f.to_local(-t)), -Pi / 2, 1e-6);
        EXPECT_NEAR(cos_theta(f.to_local(t)), 0, 1e-6);
    }
}

TEST(FiberFrame, TheNormalHasZeroAzimuthAndZeroOffset) {
    Rng rng(2, 0);
    for (int i = 0; i < 50; ++i) {
        auto [t, n] = random_tangent_normal(rng);
        FiberFrame<double> f(t, n);
        V n_local = f.to_local(n);
        EXPECT_NEAR(azimuth(n_local), 0, 1e-12);
        EXPECT_NEAR(offset_h(n_local), 0, 1e-12);
        EXPECT_NEAR(sin_theta(n_local), 0, 1e-12);
        // z = t x n has azimuth +90 degrees and h = +1 (the silhouette).
        EXPECT_NEAR(azimuth(f.to_local(cross(t, n))), Pi / 2, 1e-12);
        EXPECT_NEAR(offset_h(f.to_local(cross(t, n))), 1, 1e-12);
    }
}

TEST(FiberFrame, NormalIsOrthogonalisedAgainstTheTangent) {
    V t = normalize(V(1, 1, 0));
    FiberFrame<double> f(t, V(0, 1, 0));  // not orthogonal to t
    EXPECT_NEAR(dot(f.frame.y, t), 0, 1e-12);
    EXPECT_NEAR(length(f.to_world(f.to_local(V(0.2, -0.4, 0.7))) - V(0.2, -0.4, 0.7)), 0,
                1e-12);
}

TEST(FiberFrame, AnglesRoundTrip) {
    for (double th = -1.5; th <= 1.5; th += 0.25)
        for (double phi = -3.1; phi <= 3.1; phi += 0.3) {
            V w = direction_from_angles(th, phi);
            EXPECT_NEAR(length(w), 1, 1e-12);
            EXPECT_NEAR(fiber::theta(w), th, 1e-9);
            EXPECT_NEAR(azimuth(w), phi, 1e-9);
        }
}

// h is the signed offset of the hit from the axis along wo x t, in radii: shoot rays at a
// cylinder with known offsets and read h back from the hit's frame.
TEST(FiberFrame, OffsetHIsTheGeometricOffsetOfTheHit) {
    Rng rng(3, 0);
    const double r = 0.37;
    const V t = normalize(V(0.3, -0.2, 0.9));
    for (int i = 0; i < 200; ++i) {
        V wo = random_direction(rng);
        if (length(cross(wo, t)) < 0.1) continue;  // nearly along the fiber
        double b = 2 * rng.uniform_double() - 1;
        V e = normalize(cross(wo, t));
        // Ray towards the fiber along -wo, displaced by b r along e.
        V origin = wo * 10.0 + e * (b * r);
        V d = -wo;
        // Intersect with the cylinder |x - (x.t) t| = r around the origin.
        V o_perp = origin - t * dot(origin, t), d_perp = d - t * dot(d, t);
        double A = dot(d_perp, d_perp), B = 2 * dot(o_perp, d_perp);
        double C = dot(o_perp, o_perp) - r * r;
        double s = (-B - std::sqrt(B * B - 4 * A * C)) / (2 * A);
        V p = origin + d * s;
        V n = normalize(p - t * dot(p, t));
        FiberFrame<double> f(t, n);
        EXPECT_NEAR(offset_h(f.to_local(wo)), b, 1e-9);
    }
}

namespace {
V reflect(const V& d, const V& n) {
    return d - n * (2 * dot(d, n));
}
/// Refraction of d through a surface with normal n facing d's origin, index ratio eta.
V refract(const V& d, const V& n, double eta) {
    double cos_i = -dot(d, n);
    double cos_t = std::sqrt(1 - (1 - cos_i * cos_i) / (eta * eta));
    return d / eta + n * (cos_i / eta - cos_t);
}
/// The exit point and direction of sim2d's ray (along +x_s, offset b) after lobe p
/// through a unit circle of index eta, in sim2d coordinates embedded as (0, x_s, y_s).
std::pair<V, V> trace_sim2d_lobe(int p, double b, double eta) {
    V pos(0, -std::sqrt(1 - b * b), b), d(0, 1, 0);
    if (p == 0) return {pos, reflect(d, pos)};
    d = refract(d, pos, eta);
    for (int bounce = 0; bounce < p; ++bounce) {
        pos = pos + d * (-2 * dot(pos, d));
        if (bounce + 1 < p) d = reflect(d, pos);
    }
    return {pos, refract(d, -pos, 1 / eta)};
}
}  // namespace

// The sim2d mapping, against exact 2D ray paths: the relative azimuth in the frame of the
// exit point (wi = towards the light) equals pi - phi_s and lands on Chiang's deflection
// Phi(p, gamma_o, gamma_t) with gamma_o = asin(h) for the h of that frame.
TEST(FiberFrame, Sim2dAzimuthMapsOntoTheLobeDeflections) {
    const double eta = 1.55;
    const V tangent(1, 0, 0), wi(0, -1, 0);
    for (int p = 0; p < 3; ++p)
        for (double b = -0.95; b <= 0.95; b += 0.1) {
            auto [exit_point, wo] = trace_sim2d_lobe(p, b, eta);
            double phi_s = std::atan2(wo.z, wo.y);
            FiberFrame<double> f(tangent, exit_point);
            V wo_l = f.to_local(wo), wi_l = f.to_local(wi);
            double dphi = wrap_angle(azimuth(wi_l) - azimuth(wo_l));
            EXPECT_NEAR(wrap_angle(dphi - sim2d_phi_to_bcsdf_dphi(phi_s)), 0, 1e-9);
            double h = offset_h(wo_l);
            double deflection = lobe_deflection(p, std::asin(h), std::asin(h / eta));
            EXPECT_NEAR(wrap_angle(dphi - deflection), 0, 1e-9)
                << "p = " << p << " b = " << b;
        }
}

TEST(FiberFrame, Sim2dMappingLandmarksAndInverse) {
    EXPECT_NEAR(sim2d_phi_to_bcsdf_dphi(0.0), Pi, 1e-12);          // forward = TT side
    EXPECT_NEAR(std::abs(sim2d_phi_to_bcsdf_dphi(Pi)), 0, 1e-12);  // straight back
    for (double phi = -3.1; phi < 3.1; phi += 0.2)
        EXPECT_NEAR(bcsdf_dphi_to_sim2d_phi(sim2d_phi_to_bcsdf_dphi(phi)), phi, 1e-12);
}

// Every point of sim2d bin k maps into the models' bin [j w, (j+1) w] (mod 2 pi).
TEST(FiberFrame, Sim2dBinsMapOntoModelBins) {
    for (int bins : {4, 7, 90, 360}) {
        const double w = 2 * Pi / bins;
        for (int k = 0; k < bins; ++k) {
            int j = sim2d_bin_to_dphi_bin(k, bins);
            EXPECT_EQ(sim2d_bin_to_dphi_bin(j, bins), k);
            for (double t : {0.01, 0.5, 0.99}) {
                double dphi = sim2d_phi_to_bcsdf_dphi(-Pi + (k + t) * w);
                if (dphi < 0) dphi += 2 * Pi;
                EXPECT_GE(dphi, j * w - 1e-12) << bins << " " << k;
                EXPECT_LE(dphi, (j + 1) * w + 1e-12) << bins << " " << k;
            }
        }
    }
}

}  // namespace loom::fiber
