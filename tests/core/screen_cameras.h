#pragma once
// Cameras for tests that draw strokes on the screen (extrude's silhouettes): OpenGL-convention
// view and projection matrices, column-major as ScreenCamera holds them, and the pixel a point
// lands on.
#include <array>
#include <cmath>
#include <numbers>

#include <Eigen/Dense>

#include "geometry/screen_camera.h"
#include "geometry/types.h"

namespace shellforge::test {

inline std::array<double, 16> lookAt(const Vec3& eye, const Vec3& centre, const Vec3& up) {
    const Vec3 f = (centre - eye).normalized(), s = f.cross(up).normalized(), u = s.cross(f);
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.block<1, 3>(0, 0) = s.transpose();
    m.block<1, 3>(1, 0) = u.transpose();
    m.block<1, 3>(2, 0) = -f.transpose();
    m(0, 3) = -s.dot(eye);
    m(1, 3) = -u.dot(eye);
    m(2, 3) = f.dot(eye);
    std::array<double, 16> a{};
    Eigen::Map<Eigen::Matrix4d>(a.data()) = m;
    return a;
}

inline std::array<double, 16> perspective(double fovyDeg, double aspect, double zNear, double zFar) {
    const double t = 1.0 / std::tan(fovyDeg * std::numbers::pi / 360.0);
    Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
    m(0, 0) = t / aspect;
    m(1, 1) = t;
    m(2, 2) = (zFar + zNear) / (zNear - zFar);
    m(2, 3) = 2.0 * zFar * zNear / (zNear - zFar);
    m(3, 2) = -1.0;
    std::array<double, 16> a{};
    Eigen::Map<Eigen::Matrix4d>(a.data()) = m;
    return a;
}

// An 800 x 600 view with a 35 degree field, looking from `eye` at `centre`, z up.
inline ScreenCamera cameraAt(const Vec3& eye, const Vec3& centre) {
    ScreenCamera c;
    c.view = lookAt(eye, centre, Vec3(0, 0, 1));
    c.projection = perspective(35.0, 800.0 / 600.0, 0.1, 100.0);
    c.viewport = {800.0, 600.0};
    return c;
}

inline Vec2 toPixel(const ScreenCamera& c, const Vec3& p) {
    const Eigen::Matrix4d m = Eigen::Map<const Eigen::Matrix4d>(c.projection.data()) *
                              Eigen::Map<const Eigen::Matrix4d>(c.view.data());
    const Eigen::Vector4d clip = m * Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
    return Vec2((clip.x() / clip.w() + 1.0) * 0.5 * c.viewport[0], (1.0 - clip.y() / clip.w()) * 0.5 * c.viewport[1]);
}

}  // namespace shellforge::test
