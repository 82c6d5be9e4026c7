#pragma once
// Mesh files as vertex positions for the engine's collision model (collision.hpp), read through
// the same loader as the renderer's meshes (STL, COLLADA, OBJ, ...).

#include <marionette/collision.hpp>

namespace marionette::render {

// Reads a mesh file's vertex positions (file frame and units); errors name the file.
MeshPointsReader meshPointsReader();

} // namespace marionette::render
