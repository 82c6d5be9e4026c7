#pragma once
// A fast reader for binary STL, the format of most large robot meshes: assimp's generic
// post-processing takes seconds on a few hundred thousand triangles, this takes milliseconds.

#include "marionette/render/mesh.hpp"

#include <memory>
#include <string>

namespace marionette::render::detail {

// Reads a binary STL (recognised by its size: 84 + 50 · triangles bytes). Identical corner
// positions are welded; vertex normals average the faces around a vertex that lie within
// `creaseDegrees` of the corner's own face, so hard edges stay hard. Returns null when the file
// is not binary STL (e.g. ASCII), leaving it to assimp; `error` is set when it is broken.
std::shared_ptr<CpuMesh> readBinaryStl(const std::string& path, std::string& error, float creaseDegrees = 60.0f);

} // namespace marionette::render::detail
