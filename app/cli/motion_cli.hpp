#pragma once
// Shared by `bake` and `check`: loading a project with the user's joint renames.

#include "arguments.hpp"

#include <marionette/project.hpp>

#include <iostream>
#include <optional>
#include <string>

namespace marionette::cli {

// Declares --rename and --package-path on a parser.
inline void addProjectOptions(ArgumentParser& parser)
{
    parser.addOption("--rename", "joint renamed in the URDF since the project was saved (repeatable)", "OLD=NEW");
    parser.addOption("--package-path", "a package root for package:// URIs (repeatable)", "DIR");
}

// Loads the project, printing warnings (URDF changes) to stderr; nullopt after printing the error.
inline std::optional<LoadedProject> loadProjectForCli(const std::string& command, const ArgumentParser& parser, const std::string& path)
{
    ProjectLoadOptions options;
    for (const std::string& rename : parser.values("--rename")) {
        const auto eq = rename.find('=');
        if (eq == std::string::npos || eq == 0 || eq + 1 == rename.size()) {
            std::cerr << command << ": --rename expects OLD=NEW, got '" << rename << "'\n";
            return std::nullopt;
        }
        options.jointRenames[rename.substr(0, eq)] = rename.substr(eq + 1);
    }
    options.extraPackagePaths = parser.values("--package-path");
    auto loaded = loadProject(path, options);
    if (!loaded) {
        std::cerr << command << ": " << loaded.error().message() << "\n";
        return std::nullopt;
    }
    for (const Warning& warning : loaded->warnings)
        std::cerr << "warning: " << warning.message() << "\n";
    return std::move(loaded.value());
}

} // namespace marionette::cli
