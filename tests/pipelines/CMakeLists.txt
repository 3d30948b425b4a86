# End-to-end tests of the repository's pipelines with the real plugins, on the synthetic source
# (ground truth known) and on the real recordings in ../shared/data.
plexus_add_test(NAME lola_pipeline_test SOURCES lola_pipeline_test.cpp
  LIBRARIES pcl_io)
target_include_directories(lola_pipeline_test PRIVATE ${PROJECT_SOURCE_DIR}/plugins/sources/synthetic)
plexus_add_test(NAME baxter_pipeline_test SOURCES baxter_pipeline_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/e2e/process.cpp LIBRARIES opencv_imgcodecs)
target_include_directories(baxter_pipeline_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/e2e)
target_compile_definitions(baxter_pipeline_test PRIVATE PLEXUS_EXE="$<TARGET_FILE:plexus_cli>")
plexus_add_test(NAME g1_pipeline_test SOURCES g1_pipeline_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/e2e/process.cpp)
target_include_directories(g1_pipeline_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/e2e)
target_compile_definitions(g1_pipeline_test PRIVATE PLEXUS_EXE="$<TARGET_FILE:plexus_cli>")
plexus_add_test(NAME g1_mapping_test SOURCES g1_mapping_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/e2e/process.cpp)
target_include_directories(g1_mapping_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/e2e)
target_compile_definitions(g1_mapping_test PRIVATE PLEXUS_EXE="$<TARGET_FILE:plexus_cli>")
plexus_add_test(NAME hubo_pipeline_test SOURCES hubo_pipeline_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/e2e/process.cpp)
target_include_directories(hubo_pipeline_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/e2e
  ${PROJECT_SOURCE_DIR}/plugins/approximators/doorway)
target_compile_definitions(hubo_pipeline_test PRIVATE PLEXUS_EXE="$<TARGET_FILE:plexus_cli>")
if(TARGET plexus_rgbd_odometry)
  plexus_add_test(NAME hubo_vo_test SOURCES hubo_vo_test.cpp
    ${PROJECT_SOURCE_DIR}/tests/e2e/process.cpp)
  target_include_directories(hubo_vo_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/e2e)
  target_compile_definitions(hubo_vo_test PRIVATE PLEXUS_EXE="$<TARGET_FILE:plexus_cli>")
endif()
# pipelines/ros2_lola.yaml across processes: an independent Cyclone DDS publisher/subscriber
# (the generated C types only) around the real CLI; only when the ros2 plugin is built.
if(TARGET plexus_ros2)
  plexus_add_test(NAME ros2_lola_test SOURCES ros2_lola_test.cpp
    ${PROJECT_SOURCE_DIR}/tests/e2e/process.cpp
    ${PROJECT_SOURCE_DIR}/plugins/sources/pcd_sequence/pose_file.cpp
    LIBRARIES plexus_ros2_dds pcl_io nlohmann_json::nlohmann_json)
  target_include_directories(ros2_lola_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/e2e
    ${PROJECT_SOURCE_DIR}/plugins/sources/pcd_sequence)
  target_compile_definitions(ros2_lola_test PRIVATE PLEXUS_EXE="$<TARGET_FILE:plexus_cli>")
endif()
# pipelines/lola_split_a.yaml + lola_split_b.yaml: two CLI processes over DDS on loopback against
# the one-process lola_recording.yaml run; only when the ros2 plugin is built.
if(TARGET plexus_ros2)
  plexus_add_test(NAME lola_split_test SOURCES lola_split_test.cpp
    ${PROJECT_SOURCE_DIR}/tests/e2e/process.cpp
    LIBRARIES plexus_ros2_dds nlohmann_json::nlohmann_json)
  target_include_directories(lola_split_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/e2e)
  target_compile_definitions(lola_split_test PRIVATE PLEXUS_EXE="$<TARGET_FILE:plexus_cli>")
endif()
