# The render_png sink: each frame (or every n-th) as a PNG of the camera view and a top view.
plexus_add_plugin(NAME render_png SOURCES render_png.cpp robot_render.cpp render_png_stage.cpp
                  LIBRARIES opencv_core opencv_imgproc opencv_imgcodecs)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME render_png_test SOURCES render_png_test.cpp
                  LIBRARIES plexus_render_png_objects opencv_core opencv_imgcodecs)
endif()
