# Fuzz targets (plexus_add_fuzz_target, cmake/PlexusFuzz.cmake; fuzz/README.md). Each runs
# once over its corpus as a CTest test in ordinary builds; the crashing inputs of
# ../shared/fuzz-cases join the loader's corpus when that folder is there (never copied).
set(PLEXUS_FUZZ_CASES ${PROJECT_SOURCE_DIR}/../shared/fuzz-cases)
set(PIPELINE_LOADER_CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/pipeline_loader
  ${PROJECT_SOURCE_DIR}/pipelines)
foreach(fuzz_case yaml_manual_selfalias yaml_manual_laughs min_use_empty)
  if(EXISTS ${PLEXUS_FUZZ_CASES}/${fuzz_case})
    list(APPEND PIPELINE_LOADER_CORPUS ${PLEXUS_FUZZ_CASES}/${fuzz_case})
  endif()
endforeach()
plexus_add_fuzz_target(NAME pipeline_loader_fuzz SOURCES pipeline_loader_fuzz.cpp
  CORPUS ${PIPELINE_LOADER_CORPUS})
# It validates against the real plugins of this build.
get_property(plugin_targets GLOBAL PROPERTY PLEXUS_PLUGIN_TARGETS)
add_dependencies(pipeline_loader_fuzz ${plugin_targets})

plexus_add_fuzz_target(NAME pcd_reader_fuzz SOURCES pcd_reader_fuzz.cpp
  LIBRARIES plexus_pcd_sequence_objects CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/pcd_reader)
plexus_add_fuzz_target(NAME pose_file_fuzz SOURCES pose_file_fuzz.cpp
  LIBRARIES plexus_pcd_sequence_objects CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/pose_file)
