plexus_add_plugin(NAME self_identification
                  SOURCES self_identification.cpp self_identification_stage.cpp)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME self_identification_test SOURCES self_identification_test.cpp
                  LIBRARIES plexus_self_identification_objects)
  plexus_add_test(NAME self_identification_stage_test SOURCES self_identification_stage_test.cpp)
endif()
plexus_add_bench(NAME self_identification_bench SOURCES self_identification_bench.cpp
                 LIBRARIES plexus_self_identification_objects)
