# End-to-end tests of the repository's pipelines with the real plugins, on the synthetic source
# (ground truth known) and on the real recordings in ../shared/data.
plexus_add_test(NAME lola_pipeline_test SOURCES lola_pipeline_test.cpp
  LIBRARIES pcl_io)
target_include_directories(lola_pipeline_test PRIVATE ${PROJECT_SOURCE_DIR}/plugins/sources/synthetic)
