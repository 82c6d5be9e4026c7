#pragma once
// Robot descriptions written as xacro (ROBOT.urdf.xacro): expanded by the `xacro` program of the
// user's ROS installation, found on PATH or under AMENT_PREFIX_PATH (PREFIX/bin, PREFIX/lib/xacro).

#include "marionette/result.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace marionette {

// Is this a xacro file (by its name: .xacro)?
bool isXacroFile(std::string_view path);

// The xacro program, or an empty string when there is none.
std::string findXacro();

// Runs `xacro FILE` with the package roots added to ROS_PACKAGE_PATH (so $(find PKG) and
// package:// resolve there too) and returns the URDF it prints. Without xacro, the error says how
// to convert the file by hand; a failing xacro's error carries its message.
Result<std::string> expandXacro(const std::string& path, const std::vector<std::string>& packagePaths);

} // namespace marionette
