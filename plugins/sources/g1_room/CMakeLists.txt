# The `g1_room` source: seed 003's closed-loop simulation of a Unitree G1 in a room, ray-cast
# with the synthetic folder's depth camera (plexus_depth_camera).
plexus_add_plugin(NAME g1_room SOURCES g1_room.cpp g1_room_stage.cpp
                  LIBRARIES plexus_depth_camera)

if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME g1_room_test SOURCES g1_room_test.cpp
                  LIBRARIES plexus_g1_room_objects)
endif()
plexus_add_bench(NAME g1_room_bench SOURCES g1_room_bench.cpp
                 LIBRARIES plexus_g1_room_objects)
