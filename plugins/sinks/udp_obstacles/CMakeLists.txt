# udp_obstacles: sends obstacles to a walking controller as the UDP datagrams of docs/protocols.md.
plexus_add_plugin(NAME udp_obstacles SOURCES obstacle_datagrams.cpp udp_sender.cpp udp_obstacles.cpp)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME udp_obstacles_test SOURCES udp_obstacles_test.cpp
                  LIBRARIES plexus_udp_obstacles_objects)
endif()
