find_package(nlohmann_json 3.10 REQUIRED)

add_executable(marionette-cli
  cli/main.cpp
  cli/arguments.cpp
  cli/info.cpp
  cli/solve.cpp
  cli/bake.cpp
  cli/check.cpp
  cli/ik.cpp
  cli/import.cpp
  cli/retarget.cpp
)
target_include_directories(marionette-cli PRIVATE cli)
target_link_libraries(marionette-cli PRIVATE marionette_engine nlohmann_json::nlohmann_json)
target_compile_definitions(marionette-cli PRIVATE MARIONETTE_VERSION="${MARIONETTE_VERSION}")
marionette_warnings(marionette-cli)
# render needs the renderer (ui/), absent when MARIONETTE_BUILD_UI is off
if(TARGET marionette_render)
  target_sources(marionette-cli PRIVATE cli/render.cpp)
  target_link_libraries(marionette-cli PRIVATE marionette_render)
  target_compile_definitions(marionette-cli PRIVATE MARIONETTE_HAVE_RENDER)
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
