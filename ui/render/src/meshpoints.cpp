// Mesh files as vertex positions for the collision model.

#include "marionette/render/meshpoints.hpp"

#include "marionette/render/meshcache.hpp"

namespace marionette::render {

MeshPointsReader meshPointsReader()
{
    return [](const std::string& path) -> Result<std::vector<Eigen::Vector3d>> {
        const MeshLoadResult loaded = loadMeshFile(path);
        if (!loaded.mesh)
            return Error{"", "", loaded.error}; // already "FILE: reason"
        std::vector<Eigen::Vector3d> points;
        points.reserve(loaded.mesh->positions.size());
        for (const Eigen::Vector3f& p : loaded.mesh->positions)
            points.push_back(p.cast<double>());
        return points;
    };
}

} // namespace marionette::render
