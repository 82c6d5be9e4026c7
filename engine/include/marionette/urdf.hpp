#pragma once
// Loading a robot model from URDF (through urdfdom), with mesh URIs resolved to files.

#include "marionette/model.hpp"
#include "marionette/result.hpp"

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace marionette {

struct UrdfOptions {
    // Package roots searched for package://PKG/REST, in order, before ROS_PACKAGE_PATH and the
    // ancestors of the URDF's folder. A root R resolves PKG/REST as R/PKG/REST, or as R/REST when
    // R itself is named PKG.
    std::vector<std::string> packagePaths;
    bool useRosPackagePath = true; // also search the folders listed in $ROS_PACKAGE_PATH
};

// A mesh or texture URI that names no existing file, and why.
struct UnresolvedResource {
    std::string link;            // the link whose visual, collision or material names it
    std::string uri;             // as written in the URDF
    std::string use;             // "visual", "collision" or "texture"
    std::string package;         // PKG of package://PKG/..., empty otherwise
    bool packageNotFound = false; // true: no package root holds PKG; false: the file itself is absent
};

struct LoadedModel {
    std::shared_ptr<const Model> model;
    // Everything the loader accepted but a person should know, each naming the element: unresolved
    // meshes and textures, a <mimic> ignored on a fixed joint, a <limit> without bounds (unlimited),
    // links without inertials, a robot without mass, a closing_* frame without its partner.
    std::vector<Warning> warnings;
    std::vector<UnresolvedResource> unresolved; // the unresolved meshes and textures among the warnings
};

// Loads a URDF file. Errors name the file, the element (with its line) and the reason.
// Planar and floating joints are rejected: in Marionette the robot floats and one anchor link
// is fixed in the world instead.
Result<LoadedModel> loadUrdfFile(const std::string& path, const UrdfOptions& options = {});

// Loads URDF text; `sourceName` names it in messages, `baseDir` resolves relative mesh paths.
Result<LoadedModel> loadUrdfString(std::string_view xml, const std::string& sourceName,
                                   const std::string& baseDir, const UrdfOptions& options = {});

// Resolves a mesh or texture URI (package://, package:///, file://, absolute or relative) to an
// existing file, matching the file name case-insensitively when the exact case is absent.
// Returns an empty string when nothing matches.
std::string resolveResourceUri(std::string_view uri, const std::string& urdfDir,
                               const UrdfOptions& options);

} // namespace marionette
