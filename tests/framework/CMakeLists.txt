plexus_add_test(NAME framework_test SOURCES
  depth_jump_test.cpp
  playlist_test.cpp
  series_test.cpp
  stamp_test.cpp
  diagnostics_test.cpp
  contract_test.cpp
  pipeline_config_test.cpp
  pipeline_validation_test.cpp
  plugin_registry_test.cpp
  executor_test.cpp
  atomic_file_test.cpp
  kinematics_test.cpp
  file_glob_test.cpp
  filter_output_test.cpp
  frame_files_test.cpp
  navigation_types_test.cpp
  LIBRARIES nlohmann_json::nlohmann_json)
target_include_directories(framework_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/plugins)
