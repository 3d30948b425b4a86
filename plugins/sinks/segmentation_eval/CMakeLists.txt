plexus_add_plugin(NAME segmentation_eval
                  SOURCES segmentation_score.cpp segmentation_eval_stage.cpp)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME segmentation_eval_test SOURCES segmentation_eval_test.cpp
                  LIBRARIES plexus_segmentation_eval_objects)
endif()
# The benchmark compiles the scoring itself (the plugin's objects would bring a second plugin
# manifest next to pcd_sequence's) and reads the frame with pcd_sequence's reader.
plexus_add_bench(NAME segmentation_eval_bench
                 SOURCES segmentation_eval_bench.cpp segmentation_score.cpp
                 LIBRARIES plexus_pcd_sequence_objects)
