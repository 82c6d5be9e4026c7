# The engine: robot model, kinematics, inverse kinematics and motion. Eigen and tinyxml2 (urdfdom is the reference its URDF reader is tested against), no Qt.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
pkg_check_modules(TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)
find_package(fcl 0.7 REQUIRED)   # self-collision distances (libfcl-dev)
find_package(Qhull REQUIRED)     # convex hulls of collision meshes (libqhull-dev)
# ROS 2 trajectory YAML written by hand: a real YAML parser, not a line reader
pkg_check_modules(YAMLCPP REQUIRED IMPORTED_TARGET yaml-cpp)

add_library(marionette_engine STATIC
  src/model.cpp
  src/urdf.cpp
  src/kinematics.cpp
  src/posing.cpp
  src/tasks.cpp
  src/task_kinds/registry.cpp
  src/task_kinds/support.cpp
  src/task_kinds/position.cpp
  src/task_kinds/orientation.cpp
  src/task_kinds/axis_alignment.cpp
  src/task_kinds/pose.cpp
  src/task_kinds/center_of_mass.cpp
  src/task_kinds/joint_value.cpp
  src/task_kinds/posture.cpp
  src/task_kinds/loop_closure.cpp
  src/solver.cpp
  src/stack_json.cpp
  src/chain_ik.cpp
  src/sha256.cpp
  src/atomic_file.cpp
  src/motion.cpp
  src/project.cpp
  src/bake.cpp
  src/feasibility.cpp
  src/trajectory_io.cpp
  src/export.cpp
  src/input.cpp
  src/setup.cpp
  src/srdf.cpp
  src/xacro.cpp
  src/collision.cpp
  src/convex_hull.cpp
  src/avoidance.cpp
  src/evaluate.cpp
  src/import.cpp
  src/roles.cpp
  src/bvh.cpp
  src/mocap.cpp
  src/retarget.cpp
)
target_include_directories(marionette_engine PUBLIC include)
target_link_libraries(marionette_engine
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::TINYXML2 fcl Qhull::qhull_r PkgConfig::YAMLCPP)
set_target_properties(marionette_engine PROPERTIES POSITION_INDEPENDENT_CODE ON)
marionette_warnings(marionette_engine)

# The engine never sees Qt: no Qt include path is given to it, and this check fails the build
# as soon as a file of the engine includes a Qt header.
add_custom_target(marionette_engine_no_qt
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/CheckNoQt.cmake
  COMMENT "Checking that engine/ includes no Qt header"
  VERBATIM)
add_dependencies(marionette_engine marionette_engine_no_qt)
