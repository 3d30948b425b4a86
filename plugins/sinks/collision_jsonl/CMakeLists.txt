# JsonLineBuilder and JsonlFile are obstacle_jsonl's (whole-line, atomic appends); they are
# compiled into this plugin from there, not copied.
plexus_add_plugin(NAME collision_jsonl
                  SOURCES collision_jsonl.cpp collision_jsonl_stage.cpp
                          ${CMAKE_CURRENT_SOURCE_DIR}/../obstacle_jsonl/obstacle_jsonl.cpp)
target_include_directories(plexus_collision_jsonl_objects
                           PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../obstacle_jsonl)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME collision_jsonl_test SOURCES collision_jsonl_test.cpp
                  LIBRARIES plexus_collision_jsonl_objects nlohmann_json::nlohmann_json)
endif()
