#pragma once
// CPU triangle meshes: what assimp and the primitive generators produce, what the GPU copies and
// what picking casts rays against. Nothing here knows about OpenGL.
//
// Frames and units: a mesh's positions are in its own file's frame and units (the URDF visual's
// origin and scale place it in the link frame); normals are unit vectors in the same frame.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace marionette::render {

// A range of triangles drawn with one material.
struct SubMesh {
    std::uint32_t firstIndex = 0; // into CpuMesh::indices (a multiple of 3)
    std::uint32_t indexCount = 0; // 3 × triangles
    bool hasColor = false;        // the file gave a diffuse colour (DAE, OBJ .mtl)
    Eigen::Vector4f color = Eigen::Vector4f(0.7f, 0.7f, 0.7f, 1.0f); // RGBA in [0, 1]
    std::string texturePath;      // resolved diffuse texture, empty when none
};

class Bvh;

struct CpuMesh {
    std::string sourcePath;               // file the mesh came from, empty for a primitive
    std::vector<Eigen::Vector3f> positions; // per vertex, mesh frame
    std::vector<Eigen::Vector3f> normals;   // per vertex, unit, mesh frame
    std::vector<Eigen::Vector2f> texCoords; // per vertex, empty when the mesh has no UVs
    std::vector<std::uint32_t> indices;     // 3 per triangle, counter-clockwise seen from outside
    std::vector<SubMesh> subMeshes;         // cover indices exactly
    Eigen::Vector3f boundsMin = Eigen::Vector3f::Zero(); // axis-aligned bounds, mesh frame
    Eigen::Vector3f boundsMax = Eigen::Vector3f::Zero();
    std::shared_ptr<const Bvh> bvh;         // built at load for picking

    std::size_t vertexCount() const { return positions.size(); }
    std::size_t triangleCount() const { return indices.size() / 3; }
};

// Recomputes bounds and builds the picking hierarchy; call once after filling a mesh.
void finalizeMesh(CpuMesh& mesh);

// Unit primitives, centred at the origin, as URDF defines them.
// box: full extents `size` (m); cylinder: along z, radius and length (m); sphere: radius (m).
std::shared_ptr<const CpuMesh> makeBoxMesh(const Eigen::Vector3f& size);
std::shared_ptr<const CpuMesh> makeCylinderMesh(float radius, float length, int segments = 32);
std::shared_ptr<const CpuMesh> makeSphereMesh(float radius, int segments = 24, int rings = 16);
// Cone along +z with its base at z = 0 (arrow heads).
std::shared_ptr<const CpuMesh> makeConeMesh(float radius, float length, int segments = 24);

} // namespace marionette::render
