# self_identification_eval: scores self-identification and collision prediction against the
# scene's ground truth (seed 001, Table 1).
plexus_add_plugin(NAME self_identification_eval
                  SOURCES self_identification_score.cpp self_identification_eval_stage.cpp)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME self_identification_eval_test SOURCES self_identification_eval_test.cpp
                  LIBRARIES plexus_self_identification_eval_objects)
endif()
