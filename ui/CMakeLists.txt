# ui/: the Qt-side libraries (renderer now; document, tools and widgets later).
add_subdirectory(render)
add_subdirectory(editor)
