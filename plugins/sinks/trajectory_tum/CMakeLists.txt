# The trajectory_tum sink: a pose stream as a TUM trajectory file (evo, the TUM RGB-D tools).
# JsonlFile, obstacle_jsonl's whole-line appender, is compiled in from there.
plexus_add_plugin(NAME trajectory_tum
                  SOURCES tum_line.cpp trajectory_tum_stage.cpp
                          ${CMAKE_CURRENT_SOURCE_DIR}/../obstacle_jsonl/obstacle_jsonl.cpp)
target_include_directories(plexus_trajectory_tum_objects
                           PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../obstacle_jsonl)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME trajectory_tum_test SOURCES trajectory_tum_test.cpp
                  LIBRARIES plexus_trajectory_tum_objects)
endif()
