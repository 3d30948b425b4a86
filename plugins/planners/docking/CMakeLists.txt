# docking: seed 002 §V's docking phase, the door-frame error to P_entry and modal corrections.
plexus_add_plugin(NAME docking SOURCES docking.cpp docking_stage.cpp)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME docking_test SOURCES docking_test.cpp
                  LIBRARIES plexus_docking_objects)
endif()
