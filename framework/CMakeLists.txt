# libplexus: the types, the stage API, plugin loading, pipeline files, the executor.
add_library(plexus SHARED
  src/atomic_file.cpp
  src/camera_mount.cpp
  src/contract.cpp
  src/cpu.cpp
  src/file_glob.cpp
  src/filter_output.cpp
  src/frame_files.cpp
  src/params.cpp
  src/results.cpp
  src/rgbd.cpp
  src/ros_map.cpp
  src/sample_table.cpp
  src/series.cpp
  src/stamp.cpp
  src/types.cpp
  src/robot_types.cpp
  src/kinematics.cpp
  src/diagnostics.cpp
  src/plugin_registry.cpp
  src/yaml_document.cpp
  src/pipeline_config.cpp
  src/pipeline_validation.cpp
  src/executor.cpp
  src/run_report.cpp
  src/stage_harness.cpp
  src/text_file.cpp
  src/version.cpp
)
add_library(plexus::plexus ALIAS plexus)
target_include_directories(plexus PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The public interface is what a plugin's headers need, each dependency's include folders
# coming with its target: not ${PCL_INCLUDE_DIRS}, which holds the include folders of every
# PCL component found (OpenNI's among them) and would be baked into the installed target.
target_link_libraries(plexus
  PUBLIC Eigen3::Eigen Boost::headers pcl_common Threads::Threads opencv_core
  PRIVATE Boost::filesystem yaml-cpp nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
target_compile_definitions(plexus PRIVATE
  PLEXUS_PROJECT_VERSION="${PROJECT_VERSION}"
  PLEXUS_DEFAULT_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
set_target_properties(plexus PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  CXX_VISIBILITY_PRESET default)
install(TARGETS plexus EXPORT plexusTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/plexus DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# Every public header compiles on its own (it includes what it uses), and none but
# plexus/plugin_export.hpp pulls in Boost.DLL: one translation unit per header, built with the
# tests.
if(PLEXUS_BUILD_TESTS)
  file(GLOB_RECURSE public_headers CONFIGURE_DEPENDS
    RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/include/plexus/*.hpp)
  set(header_units)
  foreach(header IN LISTS public_headers)
    string(MAKE_C_IDENTIFIER ${header} unit)
    set(unit ${CMAKE_CURRENT_BINARY_DIR}/header_check/${unit}.cpp)
    set(text "#include \"${header}\"\n")
    if(NOT header STREQUAL "plexus/plugin_export.hpp")
      string(APPEND text "#ifdef BOOST_DLL_ALIAS\n"
             "#error \"${header} pulls in Boost.DLL: only plexus/plugin_export.hpp may\"\n"
             "#endif\n")
    endif()
    file(CONFIGURE OUTPUT ${unit} CONTENT "${text}")
    list(APPEND header_units ${unit})
  endforeach()
  add_library(plexus_header_check OBJECT ${header_units})
  target_link_libraries(plexus_header_check PRIVATE plexus GTest::gtest)
  target_compile_definitions(plexus_header_check PRIVATE PLEXUS_PLUGIN_VERSION="0")
endif()
