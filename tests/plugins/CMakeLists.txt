# Plugins for the framework's own tests. They go to build/tests/plugins (good) and
# build/tests/bad_plugins (each broken in one way), never to the real plugin folder, so they
# appear in no pipeline and in no generated docs.
set(PLEXUS_PLUGIN_OUTPUT_DIR ${PROJECT_BINARY_DIR}/tests/plugins)
unset(PLEXUS_INSTALL_PLUGIN_DIR)
plexus_add_plugin(NAME test_stages SOURCES test_stages.cpp)

set(PLEXUS_PLUGIN_OUTPUT_DIR ${PROJECT_BINARY_DIR}/tests/bad_plugins)
plexus_add_plugin(NAME zz_duplicate_stage SOURCES duplicate_stage.cpp)

add_library(plexus_bad_abi MODULE bad_abi.cpp)
target_link_libraries(plexus_bad_abi PRIVATE Boost::headers)
set_target_properties(plexus_bad_abi PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${PLEXUS_PLUGIN_OUTPUT_DIR} OUTPUT_NAME plexus_bad_abi)

# Undefined on purpose: allow it at link time so that only the loader can catch it.
plexus_add_plugin(NAME unresolved_symbol SOURCES unresolved_symbol.cpp)
set_target_properties(plexus_unresolved_symbol PROPERTIES LINK_OPTIONS "")

add_library(plexus_test_dependency SHARED dependency.cpp)
set_target_properties(plexus_test_dependency PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests/not_on_any_path)
plexus_add_plugin(NAME missing_dependency SOURCES missing_dependency.cpp
                  LIBRARIES plexus_test_dependency)
set_target_properties(plexus_missing_dependency PROPERTIES SKIP_BUILD_RPATH ON)

set_property(GLOBAL APPEND PROPERTY PLEXUS_PLUGIN_TARGETS plexus_bad_abi)
