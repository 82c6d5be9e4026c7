set(CMAKE_AUTOMOC ON)
# The editor's headless tests: real widgets under QT_QPA_PLATFORM=offscreen, OSMesa pixels.
marionette_add_test(test_editor SOURCES test_editor.cpp LIBS marionette_editor)
