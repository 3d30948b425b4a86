# joint_states: a robot's recorded joint positions, one sample per frame.
plexus_add_plugin(NAME joint_states SOURCES joint_states.cpp)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME joint_states_test SOURCES joint_states_test.cpp
    LIBRARIES plexus_joint_states_objects)
endif()
