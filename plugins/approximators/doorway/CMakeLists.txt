# doorway: seed 002 §III's floor-rectangle search behind a vehicle's doorway, and P_entry.
plexus_add_plugin(NAME doorway SOURCES doorway.cpp doorway_stage.cpp)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME doorway_test SOURCES doorway_test.cpp
                  LIBRARIES plexus_doorway_objects)
endif()
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME doorway_hubo_test SOURCES doorway_hubo_test.cpp doorway.cpp
                  LIBRARIES plexus_hubo_ingress_objects opencv_core)
endif()
