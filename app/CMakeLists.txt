find_package(nlohmann_json 3.10 REQUIRED)

add_executable(marionette-cli
  cli/main.cpp
  cli/arguments.cpp
  cli/info.cpp
  cli/solve.cpp
  cli/bake.cpp
  cli/check.cpp
  cli/ik.cpp
  cli/setup.cpp
  cli/new.cpp
  cli/import.cpp
  cli/retarget.cpp
)
# the ik line parser, a library of its own so that the fuzz targets (tests/fuzz) link it too
add_library(marionette_ik_query STATIC cli/ik_query.cpp)
target_include_directories(marionette_ik_query PUBLIC cli)
target_link_libraries(marionette_ik_query PUBLIC marionette_engine nlohmann_json::nlohmann_json)
marionette_warnings(marionette_ik_query)
target_include_directories(marionette-cli PRIVATE cli)
target_link_libraries(marionette-cli PRIVATE marionette_engine marionette_ik_query nlohmann_json::nlohmann_json)
# collision meshes for check and solve: assimp only (no Qt, no OSMesa); absent without ui/
if(TARGET marionette_meshes)
  target_link_libraries(marionette-cli PRIVATE marionette_meshes)
  target_compile_definitions(marionette-cli PRIVATE MARIONETTE_HAVE_MESHES)
endif()
target_compile_definitions(marionette-cli PRIVATE MARIONETTE_VERSION="${MARIONETTE_VERSION}")
marionette_warnings(marionette-cli)
# render needs the renderer (ui/), absent when MARIONETTE_BUILD_UI is off. It is a program of
# its own, marionette-render, so that the other commands start without loading Qt, OSMesa or
# assimp; marionette-cli runs it in its place, from its own folder or from libexec.
if(TARGET marionette_render)
  add_executable(marionette-render cli/render_main.cpp cli/render.cpp cli/arguments.cpp)
  target_include_directories(marionette-render PRIVATE cli)
  target_link_libraries(marionette-render PRIVATE marionette_render marionette_engine nlohmann_json::nlohmann_json)
  marionette_warnings(marionette-render)
  set(MARIONETTE_RENDER_DESTINATION "${CMAKE_INSTALL_LIBEXECDIR}/marionette")
  file(RELATIVE_PATH render_from_bin "/usr/${CMAKE_INSTALL_BINDIR}" "/usr/${MARIONETTE_RENDER_DESTINATION}")
  target_sources(marionette-cli PRIVATE cli/render_front.cpp)
  target_compile_definitions(marionette-cli PRIVATE MARIONETTE_HAVE_RENDER MARIONETTE_RENDER_FROM_BIN="${render_from_bin}")
  add_dependencies(marionette-cli marionette-render)
  install(TARGETS marionette-render RUNTIME DESTINATION ${MARIONETTE_RENDER_DESTINATION})
endif()
install(TARGETS marionette-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# the editor needs the ui libraries
if(TARGET marionette_editor)
  add_executable(marionette editor/main.cpp)
  target_link_libraries(marionette PRIVATE marionette_editor)
  target_compile_definitions(marionette PRIVATE MARIONETTE_VERSION="${MARIONETTE_VERSION}")
  marionette_warnings(marionette)
  install(TARGETS marionette RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
