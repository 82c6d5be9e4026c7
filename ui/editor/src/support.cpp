#include "marionette/editor/support.hpp"

#include "marionette/editor/document.hpp"

#include <marionette/feasibility.hpp>

namespace marionette::editor {

std::vector<Eigen::Vector3d> supportPolygon(const Document& document)
{
    const Project& project = document.project();
    const Model& model = document.model();
    const auto& tasks = project.stack.stack.tasks;
    const auto carrying = supportingContacts(project, model, [&](int t) { return tasks[t].enabled; });
    std::vector<Eigen::Vector2d> ground;
    for (const int c : carrying) {
        const ContactSurface& contact = project.contacts[c];
        const int link = model.findLink(contact.link);
        if (link < 0)
            continue;
        const Eigen::Isometry3d& placement = document.kinematics().linkInWorld[link];
        for (const Eigen::Vector2d& corner : contact.polygon)
            ground.push_back((placement * Eigen::Vector3d(corner.x(), corner.y(), 0.0)).head<2>());
    }
    std::vector<Eigen::Vector3d> polygon;
    if (ground.size() < 3)
        return polygon;
    for (const Eigen::Vector2d& point : convexHull(ground))
        polygon.emplace_back(point.x(), point.y(), 0.0);
    return polygon;
}

bool insideSupport(const std::vector<Eigen::Vector3d>& polygon, const Eigen::Vector3d& pointInWorld)
{
    std::vector<Eigen::Vector2d> hull;
    for (const Eigen::Vector3d& vertex : polygon)
        hull.push_back(vertex.head<2>());
    return signedDistanceInside(hull, pointInWorld.head<2>()) >= 0.0;
}

} // namespace marionette::editor
