# Installs the data Marionette's programs find at ../share/marionette relative to themselves,
# and the desktop integration (icons, desktop file, MIME type, AppStream metadata).
install(DIRECTORY "${PROJECT_SOURCE_DIR}/robots/" DESTINATION "${CMAKE_INSTALL_DATADIR}/marionette/robots"
        PATTERN "README.md" EXCLUDE)
# The sample projects name their robot relative to the source tree (../../robots/...); installed,
# share/marionette/projects sits beside share/marionette/robots, so the installed copies say ../robots.
file(GLOB sample_projects CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/projects/*.marionette")
foreach(project IN LISTS sample_projects)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${project}")
  get_filename_component(name "${project}" NAME)
  file(READ "${project}" text)
  string(REPLACE "\"urdf\": \"../../robots/" "\"urdf\": \"../robots/" installed_text "${text}")
  if(NOT installed_text MATCHES "\"urdf\": \"\\.\\./robots/")
    message(SEND_ERROR "${project}: robot.urdf must name a bundled robot as ../../robots/... to be installed")
  endif()
  file(CONFIGURE OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/installed-projects/${name}" CONTENT "${installed_text}" @ONLY)
  install(FILES "${CMAKE_CURRENT_BINARY_DIR}/installed-projects/${name}" DESTINATION "${CMAKE_INSTALL_DATADIR}/marionette/projects")
endforeach()

foreach(size 16 32 48 64 128 256)
  install(FILES icons/marionette-${size}.png
          DESTINATION "${CMAKE_INSTALL_DATADIR}/icons/hicolor/${size}x${size}/apps"
          RENAME io.github.marionette.png)
endforeach()
install(FILES icons/marionette.svg DESTINATION "${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps"
        RENAME io.github.marionette.svg)
install(FILES desktop/io.github.marionette.desktop DESTINATION "${CMAKE_INSTALL_DATADIR}/applications")
install(FILES desktop/io.github.marionette.metainfo.xml DESTINATION "${CMAKE_INSTALL_DATADIR}/metainfo")
install(FILES desktop/marionette-mime.xml DESTINATION "${CMAKE_INSTALL_DATADIR}/mime/packages"
        RENAME io.github.marionette.xml)
