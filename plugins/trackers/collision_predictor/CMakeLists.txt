plexus_add_plugin(NAME collision_predictor
                  SOURCES collision_predictor.cpp collision_predictor_stage.cpp)
# sqrt without errno: GCC vectorises the clearance loop only then (the inputs are finite).
set_source_files_properties(collision_predictor.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME collision_predictor_test SOURCES collision_predictor_test.cpp
                  LIBRARIES plexus_collision_predictor_objects)
  plexus_add_test(NAME collision_predictor_stage_test SOURCES collision_predictor_stage_test.cpp)
endif()
plexus_add_bench(NAME collision_predictor_bench SOURCES collision_predictor_bench.cpp
                 LIBRARIES plexus_collision_predictor_objects)
