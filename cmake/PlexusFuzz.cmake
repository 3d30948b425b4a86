# plexus_add_fuzz_target(NAME <name> SOURCES <files...> [LIBRARIES <targets...>]
#                        [CORPUS <folders...>])
#
# A fuzz target is a file defining `extern "C" int LLVMFuzzerTestOneInput(const uint8_t*, size_t)`.
# - With -DPLEXUS_FUZZ=ON (clang only) it links libFuzzer: build/fuzz/<name> is a fuzzer,
#   run as `build/fuzz/<name> CORPUS_DIR` (see fuzz/README.md).
# - In every other build it links fuzz/standalone_main.cpp, which feeds each file of the given
#   folders to the target once, and CTest runs it over CORPUS: the crashing inputs kept there
#   are regression tests of the ordinary suite.
option(PLEXUS_FUZZ "Build the fuzz targets with libFuzzer (needs clang)" OFF)
if(PLEXUS_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PLEXUS_FUZZ needs clang: CXX=clang++ cmake -DPLEXUS_FUZZ=ON ...")
endif()
if(PLEXUS_FUZZ)
  # Coverage instrumentation for everything plexus builds; libFuzzer's main only in the targets.
  # The sanitizers come from cmake/PlexusSanitize.cmake (address,undefined unless
  # PLEXUS_SANITIZE says otherwise), included after this file.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

function(plexus_add_fuzz_target)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBRARIES;CORPUS" ${ARGN})
  if(NOT ARG_NAME OR NOT ARG_SOURCES)
    message(FATAL_ERROR "plexus_add_fuzz_target: NAME and SOURCES are required")
  endif()
  if(PLEXUS_FUZZ)
    add_executable(${ARG_NAME} ${ARG_SOURCES})
    target_link_options(${ARG_NAME} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${ARG_NAME} ${ARG_SOURCES} ${PROJECT_SOURCE_DIR}/fuzz/standalone_main.cpp)
  endif()
  target_link_libraries(${ARG_NAME} PRIVATE plexus::plexus ${ARG_LIBRARIES})
  set_target_properties(${ARG_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  target_compile_definitions(${ARG_NAME} PRIVATE
    PLEXUS_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(NOT PLEXUS_FUZZ AND PLEXUS_BUILD_TESTS AND ARG_CORPUS)
    add_test(NAME fuzz_regression.${ARG_NAME} COMMAND ${ARG_NAME} ${ARG_CORPUS})
    set_tests_properties(fuzz_regression.${ARG_NAME} PROPERTIES
      ENVIRONMENT "PLEXUS_PLUGIN_PATH=${PLEXUS_PLUGIN_OUTPUT_DIR}" TIMEOUT 300)
  endif()
endfunction()
