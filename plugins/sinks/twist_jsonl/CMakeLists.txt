# The twist_jsonl sink: each tick's velocity command as one JSON line. JsonLineBuilder and
# JsonlFile are obstacle_jsonl's (whole-line, atomic appends), compiled in from there.
plexus_add_plugin(NAME twist_jsonl
                  SOURCES twist_jsonl.cpp twist_jsonl_stage.cpp
                          ${CMAKE_CURRENT_SOURCE_DIR}/../obstacle_jsonl/obstacle_jsonl.cpp)
target_include_directories(plexus_twist_jsonl_objects
                           PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../obstacle_jsonl)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME twist_jsonl_test SOURCES twist_jsonl_test.cpp
                  LIBRARIES plexus_twist_jsonl_objects nlohmann_json::nlohmann_json)
endif()
