set(CMAKE_AUTOMOC ON)
# The editor's headless tests: real widgets under QT_QPA_PLATFORM=offscreen, OSMesa pixels.
marionette_add_test(test_editor SOURCES test_editor.cpp LIBS marionette_editor)
# The editor's animation side: timeline, curves, export dialog, feasibility, recovery.
marionette_add_test(test_timeline SOURCES test_timeline.cpp dialogs.hpp LIBS marionette_editor)
target_compile_definitions(test_timeline PRIVATE MARIONETTE_CLI="$<TARGET_FILE:marionette-cli>" MARIONETTE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_timeline marionette-cli)
# The editor over the bad-input table: each bad robot or project shows the error, the document stays.
marionette_add_test(test_editor_bad_input SOURCES test_editor_bad_input.cpp LIBS marionette_editor)
marionette_add_test(test_robot_setup SOURCES test_robot_setup.cpp dialogs.hpp LIBS marionette_editor)
# The document core: authored vs evaluated, preview = bake, the pose tool, samples, window locks.
marionette_add_test(test_document SOURCES test_document.cpp dialogs.hpp LIBS marionette_editor)
target_compile_definitions(test_document PRIVATE MARIONETTE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# A new animator's first hour at the default window size: controls in view, words not identifiers.
marionette_add_test(test_editor_first_hour SOURCES test_editor_first_hour.cpp dialogs.hpp LIBS marionette_editor)
target_compile_definitions(test_editor_first_hour PRIVATE MARIONETTE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
