# The `synthetic` source: a ray-cast depth camera walking through a scene (the default demo).
# Its camera, intersections and depth model are the static library plexus_depth_camera, which
# baxter_scene links too.
add_library(plexus_depth_camera STATIC depth_camera.cpp depth_camera_params.cpp)
target_link_libraries(plexus_depth_camera PUBLIC plexus::plexus)
target_include_directories(plexus_depth_camera PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(plexus_depth_camera PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON POSITION_INDEPENDENT_CODE ON)

plexus_add_plugin(NAME synthetic SOURCES scene.cpp synthetic_source.cpp
                  LIBRARIES plexus_depth_camera)

if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME synthetic_test SOURCES synthetic_test.cpp
                  LIBRARIES plexus_synthetic_objects)
endif()
plexus_add_bench(NAME synthetic_bench SOURCES synthetic_bench.cpp
                 LIBRARIES plexus_synthetic_objects)
