# The superpixel_kmeans segmenter: continuous k-means over-segmentation (seed 001, 3.2).
plexus_add_plugin(NAME superpixel_kmeans SOURCES superpixel_kmeans.cpp superpixel_kmeans_stage.cpp)
# The reference and the fast loop must round their squared distances alike: no fused
# multiply-adds.
target_compile_options(plexus_superpixel_kmeans_objects PRIVATE -ffp-contract=off)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME superpixel_kmeans_test SOURCES superpixel_kmeans_test.cpp
                  LIBRARIES plexus_superpixel_kmeans_objects)
endif()
# The bench over-segments the ROI of the skeleton_roi bench scene; it compiles skeleton_roi's
# algorithm itself (linking both plugins' objects would define the plugin entry points twice).
set(roi_dir ${PROJECT_SOURCE_DIR}/plugins/filters/skeleton_roi)
plexus_add_bench(NAME superpixel_kmeans_bench
                 SOURCES superpixel_kmeans_bench.cpp superpixel_kmeans.cpp ${roi_dir}/skeleton_roi.cpp)
if(TARGET superpixel_kmeans_bench)
  target_include_directories(superpixel_kmeans_bench PRIVATE ${roi_dir})
  target_compile_options(superpixel_kmeans_bench PRIVATE -ffp-contract=off)
endif()
