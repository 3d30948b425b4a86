# The grid_png sink: the occupancy grid, its inflation, the path, the trajectory, the robot and
# the goal as a PNG every n-th frame.
plexus_add_plugin(NAME grid_png SOURCES grid_render.cpp grid_png_stage.cpp
                  LIBRARIES opencv_core opencv_imgproc opencv_imgcodecs)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME grid_png_test SOURCES grid_png_test.cpp
                  LIBRARIES plexus_grid_png_objects opencv_core opencv_imgcodecs)
endif()
