# plexus_add_test(NAME <name> SOURCES <files...> [LIBRARIES <targets...>])
#
# A GoogleTest executable whose cases CTest discovers. Tests run with PLEXUS_PLUGIN_PATH set to
# the build tree's plugin folder (so StageHarness and the CLI load this build's plugins) and
# depend on every plugin target, so `ctest` after `cmake --build` never runs stale plugins.
function(plexus_add_test)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE plexus::plexus GTest::gtest GTest::gtest_main
                        ${ARG_LIBRARIES})
  set_target_properties(${ARG_NAME} PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  target_compile_definitions(${ARG_NAME} PRIVATE
    PLEXUS_TEST_BINARY_DIR="${PROJECT_BINARY_DIR}"
    PLEXUS_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${ARG_NAME}
    PROPERTIES ENVIRONMENT "PLEXUS_PLUGIN_PATH=${PLEXUS_PLUGIN_OUTPUT_DIR}"
    DISCOVERY_TIMEOUT 60)
  set_property(GLOBAL APPEND PROPERTY PLEXUS_TEST_TARGETS ${ARG_NAME})
endfunction()
