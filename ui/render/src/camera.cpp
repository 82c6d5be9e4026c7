// Orbit camera maths: eye position, view and projection matrices, pixels ↔ rays.

#include "marionette/render/camera.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace marionette::render {

namespace {

double radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

// Unit vector from the target towards the eye.
Eigen::Vector3d backward(const Camera& camera)
{
    const double az = radians(camera.azimuth);
    const double el = radians(std::clamp(camera.elevation, -90.0, 90.0));
    return {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
}

// World up, or (looking straight down or up) the direction the azimuth points to.
Eigen::Vector3d upHint(const Camera& camera)
{
    if (std::abs(camera.elevation) < 89.9)
        return Eigen::Vector3d::UnitZ();
    const double az = radians(camera.azimuth);
    const double sign = camera.elevation > 0 ? -1.0 : 1.0;
    return sign * Eigen::Vector3d(std::cos(az), std::sin(az), 0);
}

} // namespace

Eigen::Vector3d Camera::eye() const { return target + distance * backward(*this); }

Eigen::Matrix4d Camera::view() const
{
    // camera axes in world: z backwards, x right, y up
    const Eigen::Vector3d z = backward(*this);
    const Eigen::Vector3d x = upHint(*this).cross(z).normalized();
    const Eigen::Vector3d y = z.cross(x);
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.block<1, 3>(0, 0) = x.transpose();
    m.block<1, 3>(1, 0) = y.transpose();
    m.block<1, 3>(2, 0) = z.transpose();
    const Eigen::Vector3d e = eye();
    m(0, 3) = -x.dot(e);
    m(1, 3) = -y.dot(e);
    m(2, 3) = -z.dot(e);
    return m;
}

Eigen::Matrix4d Camera::projection(double aspect) const
{
    // gluPerspective
    const double f = 1.0 / std::tan(radians(fovY) / 2);
    Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
    m(0, 0) = f / aspect;
    m(1, 1) = f;
    m(2, 2) = (farPlane + nearPlane) / (nearPlane - farPlane);
    m(2, 3) = 2 * farPlane * nearPlane / (nearPlane - farPlane);
    m(3, 2) = -1;
    return m;
}

std::optional<Camera> cameraPreset(std::string_view name)
{
    Camera camera;
    if (name == "front") {
        camera.azimuth = 0;
        camera.elevation = 0;
    } else if (name == "back") {
        camera.azimuth = 180;
        camera.elevation = 0;
    } else if (name == "side") {
        camera.azimuth = 90;
        camera.elevation = 0;
    } else if (name == "top") {
        camera.azimuth = 0;
        camera.elevation = 90;
    } else if (name == "iso") {
        camera.azimuth = 45;
        camera.elevation = 30;
    } else {
        return std::nullopt;
    }
    return camera;
}

void frameBounds(Camera& camera, const Eigen::AlignedBox3d& bounds, double aspect, double margin)
{
    if (bounds.isEmpty())
        return;
    camera.target = bounds.center();
    // the bounding sphere fits in the narrower of the two fields of view
    const double radius = std::max(bounds.diagonal().norm() / 2, 1e-3);
    const double halfY = radians(camera.fovY) / 2;
    const double halfX = std::atan(std::tan(halfY) * aspect);
    const double half = std::min(halfX, halfY);
    camera.distance = margin * radius / std::sin(half);
    camera.nearPlane = std::max(camera.distance - 4 * radius, camera.distance * 0.01);
    camera.farPlane = camera.distance + 20 * radius + 20.0;
}

std::optional<Eigen::Vector2d> projectToPixel(const Camera& camera, int width, int height,
                                              const Eigen::Vector3d& pointInWorld)
{
    const Eigen::Vector4d clip = camera.projection(double(width) / height) * camera.view()
                                 * pointInWorld.homogeneous();
    if (clip.w() <= 0)
        return std::nullopt;
    const double x = clip.x() / clip.w(), y = clip.y() / clip.w();
    return Eigen::Vector2d((x + 1) / 2 * width, (1 - y) / 2 * height);
}

Ray pixelRay(const Camera& camera, int width, int height, const Eigen::Vector2d& pixel)
{
    const double aspect = double(width) / height;
    const double tanY = std::tan(radians(camera.fovY) / 2);
    // normalised device coordinates of the pixel, then the direction in camera axes
    const double ndcX = 2 * pixel.x() / width - 1;
    const double ndcY = 1 - 2 * pixel.y() / height;
    const Eigen::Vector3d inCamera(ndcX * tanY * aspect, ndcY * tanY, -1);
    const Eigen::Matrix3d cameraInWorld = camera.view().block<3, 3>(0, 0).transpose();
    return Ray{camera.eye(), (cameraInWorld * inCamera).normalized()};
}

} // namespace marionette::render
