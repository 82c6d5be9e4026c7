// A model's visuals as CPU meshes placed in link frames, with stand-ins for missing meshes.

#include "marionette/render/robotvisuals.hpp"

#include <filesystem>
#include <set>

namespace marionette::render {

namespace {

Eigen::Vector3f toFloat(const Eigen::Vector3d& v) { return v.cast<float>(); }

// A mesh for a primitive geometry, or null for a mesh geometry.
std::shared_ptr<const CpuMesh> primitiveMesh(const Geometry& geometry)
{
    switch (geometry.type) {
    case GeometryType::Box:
        return makeBoxMesh(toFloat(geometry.size));
    case GeometryType::Cylinder:
        return makeCylinderMesh(float(geometry.size.x()), float(geometry.size.y()));
    case GeometryType::Sphere:
        return makeSphereMesh(float(geometry.size.x()));
    case GeometryType::Mesh:
        break;
    }
    return nullptr;
}

Eigen::AlignedBox3d partBounds(const VisualPart& part)
{
    Eigen::AlignedBox3d box;
    if (!part.mesh)
        return box;
    const Eigen::AlignedBox3d local(part.mesh->boundsMin.cast<double>(), part.mesh->boundsMax.cast<double>());
    for (int corner = 0; corner < 8; ++corner)
        box.extend(part.meshInLink * local.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner)));
    return box;
}

// The stand-in for a link's mesh that did not load: its first primitive collision, else a box
// around its collision meshes' origins, else a 5 cm cube at the visual origin.
VisualPart placeholderFor(const Link& link, const Visual& visual)
{
    VisualPart part;
    part.placeholder = true;
    part.color = Eigen::Vector4f(0.9f, 0.3f, 0.6f, 1.0f);
    for (const Collision& collision : link.collisions) {
        if (auto mesh = primitiveMesh(collision.geometry)) {
            part.mesh = std::move(mesh);
            part.meshInLink = Eigen::Affine3d(collision.origin.matrix());
            return part;
        }
    }
    part.mesh = makeBoxMesh(Eigen::Vector3f::Constant(0.05f));
    part.meshInLink = Eigen::Affine3d(visual.origin.matrix());
    return part;
}

} // namespace

std::vector<std::string> meshFilesOf(const Model& model)
{
    std::vector<std::string> files;
    std::set<std::string> seen;
    for (const Link& link : model.links) {
        for (const Visual& visual : link.visuals) {
            const std::string& path = visual.geometry.meshPath;
            if (visual.geometry.type == GeometryType::Mesh && !path.empty() && seen.insert(path).second)
                files.push_back(path);
        }
    }
    return files;
}

std::shared_ptr<const RobotVisuals> buildRobotVisuals(std::shared_ptr<const Model> model, MeshCache& cache)
{
    auto visuals = std::make_shared<RobotVisuals>();
    visuals->links.resize(model->links.size());
    std::set<const CpuMesh*> counted;
    for (std::size_t l = 0; l < model->links.size(); ++l) {
        const Link& link = model->links[l];
        LinkVisuals& out = visuals->links[l];
        for (const Visual& visual : link.visuals) {
            VisualPart part;
            part.meshInLink = Eigen::Affine3d(visual.origin.matrix());
            part.color = visual.color.cast<float>();
            // as RViz: a mesh file's own materials win over the URDF colour
            part.useMeshColors = true;
            part.texturePath = visual.texturePath;
            if (visual.geometry.type == GeometryType::Mesh) {
                const std::string& path = visual.geometry.meshPath;
                MeshLoadResult loaded;
                std::error_code ec;
                const bool exists = !path.empty() && std::filesystem::exists(path, ec);
                if (path.empty())
                    loaded.error = "'" + visual.geometry.meshUri + "' does not resolve to a file";
                else
                    loaded = cache.get(path);
                if (!loaded.mesh) {
                    visuals->warnings.push_back(Warning{model->sourcePath, "link '" + link.name + "'",
                                                        std::string(exists ? "unreadable" : "missing")
                                                            + " mesh, drawn as a placeholder: " + loaded.error});
                    out.parts.push_back(placeholderFor(link, visual));
                    continue;
                }
                part.mesh = loaded.mesh;
                // URDF scale (millimetre meshes say 0.001; negative entries mirror)
                part.meshInLink = part.meshInLink * Eigen::Scaling(visual.geometry.meshScale);
            } else {
                part.mesh = primitiveMesh(visual.geometry);
            }
            part.mirrored = part.meshInLink.linear().determinant() < 0;
            out.parts.push_back(std::move(part));
        }
        for (const VisualPart& part : out.parts) {
            out.bounds.extend(partBounds(part));
            if (part.mesh && counted.insert(part.mesh.get()).second)
                visuals->vertexCount += part.mesh->vertexCount();
        }
    }
    visuals->model = std::move(model);
    return visuals;
}

Eigen::AlignedBox3d robotBounds(const RobotVisuals& visuals, const std::vector<Eigen::Isometry3d>& linkInWorld)
{
    Eigen::AlignedBox3d box;
    for (std::size_t l = 0; l < visuals.links.size() && l < linkInWorld.size(); ++l) {
        const Eigen::AlignedBox3d& local = visuals.links[l].bounds;
        if (local.isEmpty()) {
            box.extend(linkInWorld[l].translation());
            continue;
        }
        for (int corner = 0; corner < 8; ++corner)
            box.extend(linkInWorld[l] * local.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner)));
    }
    return box;
}

} // namespace marionette::render
