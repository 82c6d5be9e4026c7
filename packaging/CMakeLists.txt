# The Debian package (cpack -G DEB). Its dependencies are computed by dpkg-shlibdeps from the
# libraries the programs link, so they are always Debian package names that exist.
set(CPACK_PACKAGE_NAME "marionette")
set(CPACK_PACKAGE_VENDOR "The Marionette developers")
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "pose and animate robots with whole-body inverse kinematics")
set(CPACK_PACKAGE_DESCRIPTION "Marionette loads a robot from URDF and lets you puppeteer it: drag its hands, feet,
head or centre of mass and a whole-body inverse-kinematics engine moves every joint live,
keeping a prioritised stack of tasks, joint limits and closed kinematic loops.")
set(CPACK_PACKAGE_CONTACT "The Marionette developers <marionette@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
set(CPACK_GENERATOR "DEB")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
set(CPACK_DEBIAN_PACKAGE_PRIORITY "optional")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_STRIP_FILES ON)
include(CPack)

install(FILES man/marionette-cli.1 DESTINATION "${CMAKE_INSTALL_MANDIR}/man1")
if(TARGET marionette)
  install(FILES man/marionette.1 DESTINATION "${CMAKE_INSTALL_MANDIR}/man1")
endif()
