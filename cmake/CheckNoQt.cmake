# Fails when a file of the engine includes a Qt header: the engine must stay free of Qt.
# Run as: cmake -DSOURCE_DIR=<engine dir> -P CheckNoQt.cmake
file(GLOB_RECURSE sources "${SOURCE_DIR}/*.hpp" "${SOURCE_DIR}/*.h" "${SOURCE_DIR}/*.cpp")
set(offenders "")
foreach(file IN LISTS sources)
  file(STRINGS "${file}" hits REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"](Q[A-Za-z]|Qt)")
  if(hits)
    list(APPEND offenders "${file}: ${hits}")
  endif()
endforeach()
if(offenders)
  string(REPLACE ";" "\n  " offenders "${offenders}")
  message(FATAL_ERROR "engine/ must not include Qt headers:\n  ${offenders}")
endif()
