// How photos light the thread (inverse/photo_lighting.h): the axis of a curve set and
// the azimuth of each light from the camera around it.

#include <gtest/gtest.h>

#include <loom/core/error.h>
#include <loom/inverse/photo_lighting.h>
#include <loom/render/camera.h>

#include "support/thread_capture.h"

namespace loom::inverse {
namespace {

/// A photo of a thread along x from a camera at +z, lit by \p lights.
Photo photo_with(std::vector<render::Light> lights) {
    Photo p;
    p.camera.to_world = render::look_at({0, 0, 3}, Eigen::Vector3d::Zero(), {0, 1, 0});
    p.lights = std::move(lights);
    return p;
}

TEST(PhotoLighting, TheAxisOfAPliedThreadIsItsLength) {
    const ThreadAxis axis = thread_axis(test::thread_capture(8, 1).thread);
    EXPECT_NEAR(std::abs(axis.direction.x()), 1, 1e-3);
    EXPECT_NEAR(axis.center.norm(), 0, 0.02);
    EXPECT_THROW(thread_axis(render::CurveSet{}), Error);
}

TEST(PhotoLighting, LightsAroundTheAxisFromTheCamera) {
    const ThreadAxis axis = thread_axis(test::thread_capture(8, 1).thread);
    // Beside the camera, at a right angle, straight behind; moving along the axis does
    // not change the azimuth.
    EXPECT_NEAR(
        light_azimuth_from_camera(axis, photo_with({render::PointLight{{5, 0, 3}}})), 0,
        0.5);
    EXPECT_NEAR(
        light_azimuth_from_camera(axis, photo_with({render::PointLight{{0, 2, 0}}})), 90,
        0.5);
    EXPECT_NEAR(
        light_azimuth_from_camera(axis, photo_with({render::PointLight{{-4, 0, -3}}})),
        180, 0.5);
    // A directional light counts by where it comes from: travelling towards -z, it
    // lights the camera's side.
    EXPECT_NEAR(light_azimuth_from_camera(
                    axis, photo_with({render::DirectionalLight{{0, 0, -1}}})),
                0, 0.5);
    // The largest azimuth of several lights; environments do not count.
    EXPECT_NEAR(
        light_azimuth_from_camera(axis, photo_with({render::PointLight{{0, 0, 3}},
                                                    render::DirectionalLight{{0, -1, 0}},
                                                    render::ConstantLight{RGB(1)}})),
        90, 0.5);
    EXPECT_EQ(
        light_azimuth_from_camera(axis, photo_with({render::ConstantLight{RGB(1)}})), -1);
}

TEST(PhotoLighting, BacklitMeansMoreThan120DegreesAround) {
    const ThreadAxis axis = thread_axis(test::thread_capture(8, 1).thread);
    const auto at = [&](double degrees) {
        const double a = radians(degrees);
        return photo_with(
            {render::PointLight{{0, float(3 * std::sin(a)), float(3 * std::cos(a))}}});
    };
    EXPECT_FALSE(is_backlit(axis, at(0)));
    EXPECT_FALSE(is_backlit(axis, at(115)));
    EXPECT_TRUE(is_backlit(axis, at(125)));
    EXPECT_TRUE(is_backlit(axis, at(-160)));
    // The test capture's views are lit from the front.
    const Capture c = test::thread_capture(8, 3);
    for (const Photo& p : c.photos) EXPECT_FALSE(is_backlit(axis, p)) << p.name;
}

}  // namespace
}  // namespace loom::inverse
