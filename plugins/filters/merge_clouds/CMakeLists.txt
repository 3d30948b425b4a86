plexus_add_plugin(NAME merge_clouds SOURCES merge_clouds.cpp merge_clouds_stage.cpp)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME merge_clouds_test SOURCES merge_clouds_test.cpp
                  LIBRARIES plexus_merge_clouds_objects)
endif()
