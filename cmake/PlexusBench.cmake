# plexus_add_bench(NAME <name> SOURCES <files...> [LIBRARIES <targets...>])
#
# A Google Benchmark executable in build/bench/. Benchmarks that read ../shared/data get its
# location from PLEXUS_SHARED_DATA_DIR and skip (with a message) when it is absent.
function(plexus_add_bench)
  if(NOT PLEXUS_BUILD_BENCH)
    return()
  endif()
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE plexus::plexus benchmark::benchmark ${ARG_LIBRARIES})
  set_target_properties(${ARG_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
  target_compile_definitions(${ARG_NAME} PRIVATE
    PLEXUS_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
endfunction()
