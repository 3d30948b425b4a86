# The `baxter_scene` source: seed 001's eye-to-hand Kinect watching a dual-arm Baxter, ray-cast
# with the synthetic folder's depth camera (plexus_depth_camera).
plexus_add_plugin(NAME baxter_scene SOURCES baxter_scene.cpp baxter_scene_stage.cpp
                  LIBRARIES plexus_depth_camera)

if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME baxter_scene_test SOURCES baxter_scene_test.cpp
                  LIBRARIES plexus_baxter_scene_objects)
endif()
plexus_add_bench(NAME baxter_scene_bench SOURCES baxter_scene_bench.cpp
                 LIBRARIES plexus_baxter_scene_objects)
