# marionette_render: the OpenGL 3.3 core renderer (Qt GUI and OSMesa contexts), the mesh cache
# (assimp → CPU meshes) and CPU picking. Qt Gui only, no widgets.
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui)
find_package(assimp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(Threads REQUIRED)
find_program(GLAD_EXECUTABLE glad REQUIRED)

# glad 2: an OpenGL 3.3 core loader with one function table per context, generated at build time.
set(glad_dir "${CMAKE_CURRENT_BINARY_DIR}/glad")
add_custom_command(
  OUTPUT "${glad_dir}/src/gl.c" "${glad_dir}/include/glad/gl.h" "${glad_dir}/include/KHR/khrplatform.h"
  COMMAND "${GLAD_EXECUTABLE}" --quiet --reproducible --api gl:core=3.3 --extensions ""
          --out-path "${glad_dir}" c --mx
  COMMENT "Generating the glad OpenGL 3.3 core loader (multi-context)"
  VERBATIM)
add_library(marionette_glad STATIC "${glad_dir}/src/gl.c")
target_include_directories(marionette_glad SYSTEM PUBLIC "${glad_dir}/include")
set_target_properties(marionette_glad PROPERTIES POSITION_INDEPENDENT_CODE ON C_STANDARD 11)
# generated code: compiled with the compiler's default warnings, never with -Werror

# mesh files to CPU meshes and vertex positions: assimp and no Qt, so that marionette-cli's
# collision model reads meshes without loading Qt or OSMesa
add_library(marionette_meshes STATIC
  src/meshcache.cpp
  src/stl.cpp
  src/meshpoints.cpp
  src/primitives.cpp
  src/picking.cpp
  src/camera.cpp
)
target_include_directories(marionette_meshes PUBLIC include PRIVATE src)
target_link_libraries(marionette_meshes PUBLIC marionette_engine PRIVATE assimp::assimp)
set_target_properties(marionette_meshes PROPERTIES POSITION_INDEPENDENT_CODE ON)
marionette_warnings(marionette_meshes)

add_library(marionette_render STATIC
  src/robotvisuals.cpp
  src/renderer.cpp
  src/osmesacontext.cpp
  src/qtcontext.cpp
)
target_include_directories(marionette_render PUBLIC include PRIVATE src)
target_link_libraries(marionette_render
  PUBLIC marionette_engine marionette_meshes Qt6::Gui
  PRIVATE marionette_glad assimp::assimp PkgConfig::OSMESA Threads::Threads)
set_target_properties(marionette_render PROPERTIES POSITION_INDEPENDENT_CODE ON)
marionette_warnings(marionette_render)
