# The `hubo_ingress` source: seed 002's scene (Hubo 2+ walking to a golf-cart-like vehicle with
# two head depth + colour cameras), ray-cast with the synthetic folder's plexus_depth_camera.
plexus_add_plugin(NAME hubo_ingress SOURCES hubo_ingress.cpp modal_walker.cpp hubo_ingress_stage.cpp
                  LIBRARIES plexus_depth_camera opencv_core)

if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME hubo_ingress_test SOURCES hubo_ingress_test.cpp
                  LIBRARIES plexus_hubo_ingress_objects opencv_core opencv_imgproc)
endif()
plexus_add_bench(NAME hubo_ingress_bench SOURCES hubo_ingress_bench.cpp
                 LIBRARIES plexus_hubo_ingress_objects opencv_core)
