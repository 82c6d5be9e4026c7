// Convex hulls of point sets through qhull's reentrant library (libqhull_r). Kept in its own
// translation unit: qhull's headers define many macros.

#include "marionette/collision.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace marionette {

Result<ConvexPolytope> convexHullOf(const std::vector<Eigen::Vector3d>& input)
{
    // repeated points (a mesh's vertices shared by faces) once: joggled twins would both stay
    std::vector<Eigen::Vector3d> points = input;
    auto less = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3); };
    std::sort(points.begin(), points.end(), less);
    points.erase(std::unique(points.begin(), points.end()), points.end());
    if (points.size() < 4)
        return Error{"", "", "a convex hull needs at least 4 distinct points, got " + std::to_string(points.size())};
    std::vector<coordT> coordinates;
    coordinates.reserve(points.size() * 3);
    for (const Eigen::Vector3d& p : points)
        coordinates.insert(coordinates.end(), {p.x(), p.y(), p.z()});

    // qhull's messages go to a memory stream, so that an error can name its reason
    char* messages = nullptr;
    std::size_t messagesSize = 0;
    FILE* errors = open_memstream(&messages, &messagesSize);
    qhT state;
    qhT* qh = &state;
    qh_zero(qh, errors);
    // QJ: joggle the input so that flat or coplanar point sets still give a simplicial solid
    char command[] = "qhull QJ Pp";
    const int exitCode = qh_new_qhull(qh, 3, static_cast<int>(points.size()), coordinates.data(), False, command, nullptr, errors);

    ConvexPolytope hull;
    if (exitCode == 0) {
        // vertices renumbered densely; every facet is a triangle (QJ makes them simplicial)
        std::vector<int> index(points.size(), -1);
        vertexT* vertex;
        FORALLvertices {
            const int id = qh_pointid(qh, vertex->point);
            index[id] = static_cast<int>(hull.vertices.size());
            hull.vertices.push_back(points[id]);
        }
        Eigen::Vector3d centre = Eigen::Vector3d::Zero();
        for (const Eigen::Vector3d& v : hull.vertices)
            centre += v;
        centre /= double(hull.vertices.size());
        facetT* facet;
        FORALLfacets {
            std::array<int, 3> triangle{};
            int corner = 0;
            vertexT** vertexp;
            FOREACHvertex_(facet->vertices) {
                if (corner < 3)
                    triangle[corner] = index[qh_pointid(qh, vertex->point)];
                ++corner;
            }
            if (corner != 3)
                continue;
            // counter-clockwise seen from outside: the normal points away from the centre
            const Eigen::Vector3d& a = hull.vertices[triangle[0]];
            const Eigen::Vector3d normal = (hull.vertices[triangle[1]] - a).cross(hull.vertices[triangle[2]] - a);
            if (normal.dot(a - centre) < 0)
                std::swap(triangle[1], triangle[2]);
            hull.triangles.push_back(triangle);
        }
    }
    qh_freeqhull(qh, !qh_ALL);
    int curlong = 0, totlong = 0;
    qh_memfreeshort(qh, &curlong, &totlong);
    std::fclose(errors);
    const std::string reason = messages ? std::string(messages, messagesSize) : std::string();
    std::free(messages);
    if (exitCode != 0 || hull.triangles.empty())
        return Error{"", "", "qhull found no convex hull: " + (reason.empty() ? std::string("exit code ") + std::to_string(exitCode) : reason)};
    return hull;
}

} // namespace marionette
