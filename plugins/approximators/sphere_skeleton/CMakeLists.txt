plexus_add_plugin(NAME sphere_skeleton SOURCES sphere_skeleton.cpp sphere_skeleton_stage.cpp)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME sphere_skeleton_test SOURCES sphere_skeleton_test.cpp
                  LIBRARIES plexus_sphere_skeleton_objects)
  plexus_add_test(NAME sphere_skeleton_stage_test SOURCES sphere_skeleton_stage_test.cpp)
endif()
plexus_add_bench(NAME sphere_skeleton_bench SOURCES sphere_skeleton_bench.cpp
                 LIBRARIES plexus_sphere_skeleton_objects)
