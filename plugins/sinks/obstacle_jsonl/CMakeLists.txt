plexus_add_plugin(NAME obstacle_jsonl SOURCES obstacle_jsonl.cpp obstacle_jsonl_stage.cpp)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME obstacle_jsonl_test SOURCES obstacle_jsonl_test.cpp
                  LIBRARIES plexus_obstacle_jsonl_objects nlohmann_json::nlohmann_json)
  plexus_add_test(NAME obstacle_jsonl_stage_test SOURCES obstacle_jsonl_stage_test.cpp
                  LIBRARIES nlohmann_json::nlohmann_json)
endif()
