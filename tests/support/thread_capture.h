#pragma once

// The test scene of the inversion tests: a 2-ply thread along x photographed from around
// its axis under a point light, a directional light and a dim sky (images left empty).

#include <cmath>

#include <loom/inverse/capture.h>
#include <loom/render/camera.h>

namespace loom::test {

/// \p views photos of \p size x \p size pixels; view k looks at the thread from azimuth
/// 0.9 k radians about its axis, from 3 units away (view 0 from +z).
inline inverse::Capture thread_capture(int size, int views) {
    inverse::Capture c;
    inverse::StraightThread t;
    t.start = {-1.2, 0, 0};
    t.end = {1.2, 0, 0};
    t.thread_radius = 0.15;
    t.pitch = 0.6;
    c.thread = inverse::straight_thread_curves(t);
    c.thread_radius = t.thread_radius;
    for (int k = 0; k < views; ++k) {
        inverse::Photo p;
        p.name = "view" + std::to_string(k);
        const double a = 0.9 * k;
        const Eigen::Vector3d origin(0, 3 * std::sin(a), 3 * std::cos(a));
        p.camera.to_world = render::look_at(origin, Eigen::Vector3d::Zero(),
                                            {0, std::cos(a), -std::sin(a)});
        p.camera.fov_deg = 20;
        p.camera.width = p.camera.height = size;
        p.camera.filter = render::PixelFilter::Box;
        p.lights.push_back(render::PointLight{{1, 2, 3}, RGB(6)});
        p.lights.push_back(
            render::DirectionalLight{normalize(Vec3f(-1, -0.5f, -1)), RGB(1)});
        p.lights.push_back(render::ConstantLight{RGB(0.05f)});
        c.photos.push_back(p);
    }
    return c;
}

}  // namespace loom::test
