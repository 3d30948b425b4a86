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
