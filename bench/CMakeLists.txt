# Benchmark-only plugins (baselines), built into build/bench/plugins so that they appear in no
# pipeline of the repository and in no generated docs. bench/compare_lola.sh uses them.
set(PLEXUS_PLUGIN_OUTPUT_DIR ${PROJECT_BINARY_DIR}/bench/plugins)
unset(PLEXUS_INSTALL_PLUGIN_DIR)
plexus_add_plugin(NAME pcl_voxel_grid SOURCES plugins/pcl_voxel_grid.cpp LIBRARIES pcl_filters)

# ROS 2 over loopback (docs/performance.md): two processes, the ros2 plugin's conversions over
# Cyclone DDS; only when the plugin's library is built.
if(TARGET plexus_ros2_dds)
  plexus_add_bench(NAME ros2_loopback_bench SOURCES ros2_loopback_bench.cpp
                   LIBRARIES plexus_ros2_dds)
endif()
