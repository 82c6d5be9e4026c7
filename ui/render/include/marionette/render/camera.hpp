#pragma once
// An orbit camera around a target point, and the projections between world and pixels.
//
// World frame: z up, the ground is z = 0, robots face +x (the ROS convention).
// Pixels: (0, 0) is the top-left corner of the image, x to the right, y down, in pixels.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string_view>

namespace marionette::render {

struct Camera {
    Eigen::Vector3d target = Eigen::Vector3d(0, 0, 0.5); // orbit centre, world frame (m)
    double azimuth = 45.0;    // deg about world +z, 0 = camera on the +x side looking at −x
    double elevation = 25.0;  // deg above the horizontal plane through the target, in [−90, 90]
    double distance = 3.0;    // m from the target
    double fovY = 40.0;       // vertical field of view (deg)
    double nearPlane = 0.01;  // m
    double farPlane = 100.0;  // m

    Eigen::Vector3d eye() const;           // camera position, world frame (m)
    Eigen::Matrix4d view() const;          // world → camera (OpenGL: camera looks along −z)
    Eigen::Matrix4d projection(double aspect) const; // camera → clip, aspect = width / height
};

// Named views: front (from +x), back, side (from +y, the robot's left), top, iso.
std::optional<Camera> cameraPreset(std::string_view name);

// Moves target and distance so that a box (world frame, m) fills the view at the camera's
// current direction; `margin` > 1 leaves room around it.
void frameBounds(Camera& camera, const Eigen::AlignedBox3d& bounds, double aspect, double margin = 1.15);

struct Ray {
    Eigen::Vector3d origin;    // world frame (m)
    Eigen::Vector3d direction; // world frame, unit
};

// The world point's pixel position (continuous: pixel (i, j) covers [i, i+1) × [j, j+1), top-left
// origin); nullopt behind the camera.
std::optional<Eigen::Vector2d> projectToPixel(const Camera& camera, int width, int height,
                                              const Eigen::Vector3d& pointInWorld);
// The ray from the eye through a continuous pixel position (the centre of pixel (i, j) is
// (i + 0.5, j + 0.5)), world frame.
Ray pixelRay(const Camera& camera, int width, int height, const Eigen::Vector2d& pixel);

} // namespace marionette::render
