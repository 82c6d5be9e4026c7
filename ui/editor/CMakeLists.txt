# marionette_editor: the document with its undo stack, the viewport and its tools, the panels
# and the main window (Qt Widgets).
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets OpenGLWidgets)
set(CMAKE_AUTOMOC ON)

add_library(marionette_editor STATIC
  include/marionette/editor/document.hpp
  include/marionette/editor/viewport.hpp
  include/marionette/editor/panels.hpp
  include/marionette/editor/mainwindow.hpp
  include/marionette/editor/support.hpp
  src/document.cpp
  src/viewport.cpp
  src/panels.cpp
  src/mainwindow.cpp
  src/support.cpp
)
target_include_directories(marionette_editor PUBLIC include)
target_link_libraries(marionette_editor
  PUBLIC marionette_engine marionette_render Qt6::Widgets Qt6::OpenGLWidgets)
target_compile_definitions(marionette_editor PRIVATE MARIONETTE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
marionette_warnings(marionette_editor)
