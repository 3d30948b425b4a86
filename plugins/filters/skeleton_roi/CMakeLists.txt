# The skeleton_roi filter: points within r_ROI of a robot's skeleton (seed 001, 3.1).
plexus_add_plugin(NAME skeleton_roi SOURCES skeleton_roi.cpp skeleton_roi_stage.cpp)
# Both methods must round their squared distances alike: no fused multiply-adds.
target_compile_options(plexus_skeleton_roi_objects PRIVATE -ffp-contract=off)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME skeleton_roi_test SOURCES skeleton_roi_test.cpp
                  LIBRARIES plexus_skeleton_roi_objects)
endif()
plexus_add_bench(NAME skeleton_roi_bench SOURCES skeleton_roi_bench.cpp
                 LIBRARIES plexus_skeleton_roi_objects)
