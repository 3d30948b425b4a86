# navigation_eval: a navigation run scored against its ground truth (seed 003, §5.3).
plexus_add_plugin(NAME navigation_eval SOURCES trajectory_error.cpp navigation_eval_stage.cpp)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME navigation_eval_test SOURCES navigation_eval_test.cpp
                  LIBRARIES plexus_navigation_eval_objects)
endif()
