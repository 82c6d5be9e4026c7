set(CMAKE_AUTOMOC ON)
# CLI tests run the built marionette-cli as a user would.
marionette_add_test(test_cli_info SOURCES test_cli_info.cpp LIBS Qt6::Core)
target_compile_definitions(test_cli_info PRIVATE MARIONETTE_CLI="$<TARGET_FILE:marionette-cli>")
add_dependencies(test_cli_info marionette-cli)
