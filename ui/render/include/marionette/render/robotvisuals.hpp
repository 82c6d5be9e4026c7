#pragma once
// What a robot looks like: for every link, its visual parts as CPU meshes placed in the link
// frame. Built once per model (after its meshes are in the cache) and then only read, shared by
// the renderer, every ghost of the robot and picking.

#include "marionette/model.hpp"
#include "marionette/render/mesh.hpp"
#include "marionette/render/meshcache.hpp"
#include "marionette/result.hpp"

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

namespace marionette::render {

// One drawable piece of a link.
struct VisualPart {
    std::shared_ptr<const CpuMesh> mesh;
    // mesh frame → link frame: the URDF visual origin times the scale (possibly mirrored).
    Eigen::Affine3d meshInLink = Eigen::Affine3d::Identity();
    bool mirrored = false;      // det(meshInLink) < 0: triangles wind clockwise after placing
    bool useMeshColors = true;  // submeshes with a file colour (DAE, OBJ) keep it, as in RViz
    Eigen::Vector4f color = Eigen::Vector4f(0.7f, 0.7f, 0.7f, 1.0f); // RGBA, the URDF material (or grey)
    std::string texturePath;    // the URDF material's texture, empty when none
    bool placeholder = false;   // stands in for a mesh that could not be loaded
};

struct LinkVisuals {
    std::vector<VisualPart> parts;
    Eigen::AlignedBox3d bounds; // of all parts, link frame (m); empty when the link has none
};

struct RobotVisuals {
    std::shared_ptr<const Model> model;
    std::vector<LinkVisuals> links;   // per model link
    std::vector<Warning> warnings;    // meshes that were missing or unreadable, naming the file
    std::size_t vertexCount = 0;      // Σ over distinct meshes
};

// Every mesh file the model's visuals reference (resolved paths, repeats removed); hand them to
// a MeshLoadJob to load them off the UI thread before calling buildRobotVisuals.
std::vector<std::string> meshFilesOf(const Model& model);

// Builds the visuals, loading through `cache` whatever is not loaded yet (on this thread).
// A missing or unreadable mesh is replaced by the link's first primitive collision geometry, or
// by a placeholder box the size of the link's collision bounds (5 cm when unknown), and adds a
// warning naming the link and the file; it never fails.
std::shared_ptr<const RobotVisuals> buildRobotVisuals(std::shared_ptr<const Model> model, MeshCache& cache);

// Bounds of the whole robot placed by `linkInWorld` (per link), world frame (m).
Eigen::AlignedBox3d robotBounds(const RobotVisuals& visuals, const std::vector<Eigen::Isometry3d>& linkInWorld);

} // namespace marionette::render
