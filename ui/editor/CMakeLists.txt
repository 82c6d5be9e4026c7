# marionette_editor: the document with its undo stack, the viewport and its tools, the panels
# and the main window (Qt Widgets).
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets OpenGLWidgets Concurrent)
set(CMAKE_AUTOMOC ON)

add_library(marionette_editor STATIC
  include/marionette/editor/document.hpp
  include/marionette/editor/viewport.hpp
  include/marionette/editor/panels.hpp
  include/marionette/editor/taskpanel.hpp
  include/marionette/editor/jointpanel.hpp
  include/marionette/editor/robottree.hpp
  include/marionette/editor/propertiespanel.hpp
  include/marionette/editor/solverpanel.hpp
  include/marionette/editor/mainwindow.hpp
  include/marionette/editor/support.hpp
  include/marionette/editor/analysis.hpp
  include/marionette/editor/timeline.hpp
  include/marionette/editor/curves.hpp
  include/marionette/editor/exportdialog.hpp
  include/marionette/editor/autosave.hpp
  include/marionette/editor/samples.hpp
  include/marionette/editor/onionskin.hpp
  src/document.cpp
  src/documentedits.cpp
  src/documentclips.cpp
  src/documentpose.cpp
  src/documentinternal.hpp
  include/marionette/editor/posetool.hpp
  src/posetool.cpp
  src/gizmo.hpp
  src/gizmo.cpp
  src/viewport.cpp
  src/viewportscene.hpp
  src/viewportscene.cpp
  src/taskpanel.cpp
  src/jointpanel.cpp
  src/robottree.cpp
  src/propertiespanel.cpp
  src/solverpanel.cpp
  src/mainwindow.cpp
  src/mainwindowposing.cpp
  src/mainwindowanimation.cpp
  src/support.cpp
  src/analysis.cpp
  src/playback.cpp
  src/timelineview.cpp
  src/timelinepanel.cpp
  include/marionette/editor/wording.hpp
  src/wording.cpp
  src/flowlayout.hpp
  src/flowlayout.cpp
  src/curves.cpp
  src/exportdialog.cpp
  src/autosave.cpp
  include/marionette/editor/robotsetupdialog.hpp
  src/robotsetupdialog.cpp
  src/samples.cpp
  src/onionskin.cpp
  include/marionette/editor/reusedialogs.hpp
  src/reusedialogs.cpp
)
target_include_directories(marionette_editor PUBLIC include)
target_link_libraries(marionette_editor
  PUBLIC marionette_engine marionette_render Qt6::Widgets Qt6::OpenGLWidgets Qt6::Concurrent)
target_compile_definitions(marionette_editor PRIVATE MARIONETTE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
marionette_warnings(marionette_editor)
