// CPU picking: a median-split bounding-volume hierarchy per mesh and Möller–Trumbore triangles.

#include "marionette/render/picking.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace marionette::render {

namespace {

constexpr std::uint32_t leafSize = 4;

// Slab test: the entry distance of the ray into the box, or +inf when it misses within tMax.
double rayBoxEntry(const Eigen::Vector3f& min, const Eigen::Vector3f& max, const Eigen::Vector3d& origin,
                   const Eigen::Vector3d& inverseDirection, double tMax)
{
    double t0 = 0.0, t1 = tMax;
    for (int axis = 0; axis < 3; ++axis) {
        double a = (min[axis] - origin[axis]) * inverseDirection[axis];
        double b = (max[axis] - origin[axis]) * inverseDirection[axis];
        if (a > b)
            std::swap(a, b);
        // NaN from 0 · inf (ray in the slab's plane) leaves the interval as it is
        if (a > t0)
            t0 = a;
        if (b < t1)
            t1 = b;
        if (t0 > t1)
            return std::numeric_limits<double>::infinity();
    }
    return t0;
}

// Möller–Trumbore; both faces count.
std::optional<double> rayTriangle(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                  const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c)
{
    const Eigen::Vector3d e1 = b - a, e2 = c - a;
    const Eigen::Vector3d p = direction.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-300)
        return std::nullopt;
    const double invDet = 1.0 / det;
    const Eigen::Vector3d s = origin - a;
    const double u = s.dot(p) * invDet;
    if (u < 0.0 || u > 1.0)
        return std::nullopt;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = direction.dot(q) * invDet;
    if (v < 0.0 || u + v > 1.0)
        return std::nullopt;
    const double t = e2.dot(q) * invDet;
    if (t < 0.0)
        return std::nullopt;
    return t;
}

} // namespace

Bvh::Bvh(const CpuMesh& mesh)
{
    const auto triangles = static_cast<std::uint32_t>(mesh.triangleCount());
    if (triangles == 0)
        return;
    // per triangle: bounds and centroid, so the build never goes back to the indices
    BuildData build;
    build.min.resize(triangles);
    build.max.resize(triangles);
    build.centroid.resize(triangles);
    m_order.resize(triangles);
    for (std::uint32_t i = 0; i < triangles; ++i) {
        const Eigen::Vector3f& a = mesh.positions[mesh.indices[3 * std::size_t(i)]];
        const Eigen::Vector3f& b = mesh.positions[mesh.indices[3 * std::size_t(i) + 1]];
        const Eigen::Vector3f& c = mesh.positions[mesh.indices[3 * std::size_t(i) + 2]];
        m_order[i] = i;
        build.min[i] = a.cwiseMin(b).cwiseMin(c);
        build.max[i] = a.cwiseMax(b).cwiseMax(c);
        build.centroid[i] = (build.min[i] + build.max[i]) / 2;
    }
    m_nodes.reserve(triangles); // median splits leave at least two triangles per leaf
    this->build(build, 0, triangles);
    m_nodes.shrink_to_fit();
}

std::uint32_t Bvh::build(const BuildData& data, std::uint32_t begin, std::uint32_t end)
{
    const auto index = static_cast<std::uint32_t>(m_nodes.size());
    m_nodes.push_back(Node{});
    // bounds of the triangles and of their centroids
    Eigen::Vector3f min = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
    Eigen::Vector3f max = -min;
    Eigen::Vector3f cmin = min, cmax = max;
    for (std::uint32_t i = begin; i < end; ++i) {
        const std::uint32_t t = m_order[i];
        min = min.cwiseMin(data.min[t]);
        max = max.cwiseMax(data.max[t]);
        cmin = cmin.cwiseMin(data.centroid[t]);
        cmax = cmax.cwiseMax(data.centroid[t]);
    }
    m_nodes[index].min = min;
    m_nodes[index].max = max;
    Eigen::Vector3f extent = cmax - cmin;
    int axis = 0;
    extent.maxCoeff(&axis);
    if (end - begin <= leafSize || extent[axis] <= 0.0f) {
        m_nodes[index].first = begin;
        m_nodes[index].count = end - begin;
        return index;
    }
    // split at the median centroid along the widest axis
    const std::uint32_t middle = begin + (end - begin) / 2;
    std::nth_element(m_order.begin() + begin, m_order.begin() + middle, m_order.begin() + end,
                     [&](std::uint32_t a, std::uint32_t b) { return data.centroid[a][axis] < data.centroid[b][axis]; });
    build(data, begin, middle);
    const std::uint32_t right = build(data, middle, end);
    m_nodes[index].first = right;
    m_nodes[index].count = 0;
    return index;
}

std::optional<Bvh::Hit> Bvh::intersect(const CpuMesh& mesh, const Eigen::Vector3d& origin,
                                       const Eigen::Vector3d& direction, double tMax) const
{
    if (m_nodes.empty())
        return std::nullopt;
    const Eigen::Vector3d inverse = direction.cwiseInverse();
    std::optional<Hit> best;
    double bestT = tMax;
    std::uint32_t stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const Node& node = m_nodes[stack[--top]];
        if (rayBoxEntry(node.min, node.max, origin, inverse, bestT) > bestT)
            continue;
        if (node.count > 0) {
            for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
                const std::uint32_t t = m_order[i];
                const auto t3 = 3 * static_cast<std::size_t>(t);
                const auto hit = rayTriangle(origin, direction, mesh.positions[mesh.indices[t3]].cast<double>(),
                                             mesh.positions[mesh.indices[t3 + 1]].cast<double>(),
                                             mesh.positions[mesh.indices[t3 + 2]].cast<double>());
                if (hit && *hit <= bestT) {
                    bestT = *hit;
                    best = Hit{*hit, t};
                }
            }
            continue;
        }
        // inner node: both children, left is the next node
        const auto self = static_cast<std::uint32_t>(&node - m_nodes.data());
        assert(top + 2 <= 64);
        stack[top++] = node.first;
        stack[top++] = self + 1;
    }
    return best;
}

std::optional<PickResult> pick(const Scene& scene, const Ray& ray)
{
    std::optional<PickResult> best;
    double bestDistance = std::numeric_limits<double>::infinity();
    for (std::size_t r = 0; r < scene.robots.size(); ++r) {
        const RobotInstance& robot = scene.robots[r];
        if (!robot.pickable || !robot.visuals)
            continue;
        const auto& links = robot.visuals->links;
        for (std::size_t l = 0; l < links.size() && l < robot.linkInWorld.size(); ++l) {
            for (const VisualPart& part : links[l].parts) {
                if (!part.mesh || !part.mesh->bvh)
                    continue;
                // the ray into the mesh frame: t keeps its meaning because the map is affine
                const Eigen::Affine3d meshInWorld = robot.linkInWorld[l] * part.meshInLink;
                const Eigen::Affine3d worldInMesh = meshInWorld.inverse();
                const Eigen::Vector3d origin = worldInMesh * ray.origin;
                const Eigen::Vector3d direction = worldInMesh.linear() * ray.direction;
                const auto hit = part.mesh->bvh->intersect(*part.mesh, origin, direction, bestDistance);
                if (!hit || hit->t >= bestDistance)
                    continue;
                bestDistance = hit->t;
                const auto t3 = 3 * static_cast<std::size_t>(hit->triangle);
                const Eigen::Vector3d a = meshInWorld * part.mesh->positions[part.mesh->indices[t3]].cast<double>();
                const Eigen::Vector3d b = meshInWorld * part.mesh->positions[part.mesh->indices[t3 + 1]].cast<double>();
                const Eigen::Vector3d c = meshInWorld * part.mesh->positions[part.mesh->indices[t3 + 2]].cast<double>();
                Eigen::Vector3d normal = (b - a).cross(c - a).normalized();
                if (normal.dot(ray.direction) > 0)
                    normal = -normal;
                best = PickResult{static_cast<int>(r), static_cast<int>(l), ray.origin + hit->t * ray.direction,
                                  normal, hit->t};
            }
        }
    }
    return best;
}

std::optional<PickResult> pickPixel(const Scene& scene, int width, int height, const Eigen::Vector2d& pixel)
{
    return pick(scene, pixelRay(scene.camera, width, height, pixel));
}

} // namespace marionette::render
