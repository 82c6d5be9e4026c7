# Installs the data Marionette's programs find at ../share/marionette relative to themselves,
# and the desktop integration (icons, desktop file, MIME type, AppStream metadata).
install(DIRECTORY "${PROJECT_SOURCE_DIR}/robots/" DESTINATION "${CMAKE_INSTALL_DATADIR}/marionette/robots"
        PATTERN "README.md" EXCLUDE)
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/projects")
  install(DIRECTORY projects/ DESTINATION "${CMAKE_INSTALL_DATADIR}/marionette/projects")
endif()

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
