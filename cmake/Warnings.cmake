# marionette_warnings(target): the project's warning set, errors when MARIONETTE_WERROR is on.
function(marionette_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(MARIONETTE_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
