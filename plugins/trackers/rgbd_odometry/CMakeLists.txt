# rgbd_odometry: OpenCV's own cv::rgbd::RgbdOdometry (opencv_contrib's rgbd module, Debian's
# libopencv-contrib-dev) as a tracker stage, the anchor visual_odometry is compared with.
# Without the module the plugin is skipped, not the build failed.
find_package(OpenCV 4 QUIET COMPONENTS core imgproc rgbd)
find_path(PLEXUS_OPENCV_RGBD_HEADER opencv2/rgbd.hpp HINTS ${OpenCV_INCLUDE_DIRS}
          PATH_SUFFIXES opencv4)
if(NOT OpenCV_FOUND OR NOT TARGET opencv_rgbd OR NOT PLEXUS_OPENCV_RGBD_HEADER)
  message(STATUS "rgbd_odometry: skipped, OpenCV's rgbd module (opencv2/rgbd.hpp, "
                 "libopencv-contrib-dev) was not found")
  return()
endif()
plexus_add_plugin(NAME rgbd_odometry SOURCES rgbd_odometry_stage.cpp
                  LIBRARIES opencv_core opencv_imgproc opencv_rgbd)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME rgbd_odometry_test SOURCES rgbd_odometry_test.cpp
                  LIBRARIES opencv_core opencv_imgproc)
endif()
