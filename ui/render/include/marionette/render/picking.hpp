#pragma once
// CPU picking: casting a ray against the robots' triangles, through one bounding-volume
// hierarchy per mesh. No GPU involved, so headless tests and tools use it as the viewport does.

#include "marionette/render/camera.hpp"
#include "marionette/render/mesh.hpp"
#include "marionette/render/scene.hpp"

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <vector>

namespace marionette::render {

// An axis-aligned bounding-volume hierarchy over a mesh's triangles, in the mesh frame.
class Bvh {
public:
    explicit Bvh(const CpuMesh& mesh); // keeps no reference to the mesh

    // Nearest hit of origin + t·direction with t in [0, tMax] (t in units of |direction|, not
    // necessarily unit); the triangle index and t, or nullopt.
    struct Hit {
        double t = 0.0;
        std::uint32_t triangle = 0;
    };
    std::optional<Hit> intersect(const CpuMesh& mesh, const Eigen::Vector3d& origin,
                                 const Eigen::Vector3d& direction, double tMax) const;

private:
    struct Node {
        Eigen::Vector3f min = Eigen::Vector3f::Zero();
        Eigen::Vector3f max = Eigen::Vector3f::Zero();
        std::uint32_t first = 0; // leaf: first triangle in m_order; inner: right child index
        std::uint32_t count = 0; // triangles in a leaf, 0 for an inner node (left child = this + 1)
    };
    struct BuildData {
        std::vector<Eigen::Vector3f> min, max, centroid; // per triangle, mesh frame
    };
    std::uint32_t build(const BuildData& data, std::uint32_t begin, std::uint32_t end);
    std::vector<Node> m_nodes;
    std::vector<std::uint32_t> m_order; // triangle indices, grouped by leaf
};

struct PickResult {
    int robot = -1;                               // index into Scene::robots
    int link = -1;                                // link of that robot's model
    Eigen::Vector3d pointInWorld = Eigen::Vector3d::Zero(); // hit point (m)
    Eigen::Vector3d normalInWorld = Eigen::Vector3d::Zero(); // geometric normal, unit, facing the ray
    double distance = 0.0;                        // from the ray origin (m)
};

// The nearest pickable link hit by the ray (world frame), or nullopt.
std::optional<PickResult> pick(const Scene& scene, const Ray& ray);
// The same through a pixel of a width × height view (top-left origin).
std::optional<PickResult> pickPixel(const Scene& scene, int width, int height, const Eigen::Vector2d& pixel);

} // namespace marionette::render
