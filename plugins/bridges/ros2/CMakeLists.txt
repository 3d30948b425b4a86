# ros2: ROS 2's wire format over Eclipse Cyclone DDS's C API, without ROS (Debian 12 has no
# rclcpp). The message types are IDL written by hand from ROS 2 Humble's .msg files (idl/),
# compiled by Cyclone's idlc at build time into C in the build folder. Without Cyclone DDS
# (cyclonedds-dev, cyclonedds-tools: scripts/setup.sh installs them) the plugin is skipped,
# not the build failed.
find_package(CycloneDDS CONFIG QUIET)
find_program(PLEXUS_IDLC_EXECUTABLE idlc)
if(NOT CycloneDDS_FOUND OR NOT TARGET CycloneDDS::ddsc OR NOT COMMAND idlc_generate
   OR NOT PLEXUS_IDLC_EXECUTABLE)
  message(STATUS "ros2: skipped, Eclipse Cyclone DDS (cyclonedds-dev with its CMake "
                 "package, and idlc from cyclonedds-tools) was not found")
  return()
endif()

# idlc writes C; only this folder's targets compile it.
enable_language(C)

file(GLOB_RECURSE ros2_idl_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/idl/*.idl)
list(SORT ros2_idl_files)
# BASE_DIR keeps idl/<pkg>/msg/<Name>.idl as <build>/<pkg>/msg/<Name>.{c,h}, so the generated
# headers include each other as "std_msgs/msg/Header.h". @final everywhere (XCDR1, no
# DHEADERs) is what rmw_cyclonedds_cpp puts on the wire.
idlc_generate(TARGET plexus_ros2_idl FILES ${ros2_idl_files}
              BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/idl
              INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/idl
              DEFAULT_EXTENSIBILITY final)

# The generated message code and the C++ layer over Cyclone (participant, topics, QoS, reader
# and writer), one static library for the plugin and its tests; position independent since
# the plugin is a shared module.
add_library(plexus_ros2_dds STATIC dds.cpp dds_loopback.cpp message.cpp conversions_sensor.cpp
            conversions_nav.cpp)
target_link_libraries(plexus_ros2_dds PUBLIC plexus::plexus CycloneDDS::ddsc
                      PRIVATE plexus_ros2_idl)
target_include_directories(plexus_ros2_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           ${CMAKE_CURRENT_BINARY_DIR})
set_target_properties(plexus_ros2_dds PROPERTIES POSITION_INDEPENDENT_CODE ON
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
                      C_VISIBILITY_PRESET hidden)
add_dependencies(plexus_ros2_dds plexus_ros2_idl_generate)

if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME ros2_cdr_test SOURCES ros2_cdr_test.cpp LIBRARIES plexus_ros2_dds)
  plexus_add_test(NAME ros2_dds_test SOURCES ros2_dds_test.cpp LIBRARIES plexus_ros2_dds)
  plexus_add_test(NAME conversions_sensor_test SOURCES conversions_sensor_test.cpp
                  LIBRARIES plexus_ros2_dds)
  plexus_add_test(NAME conversions_nav_test SOURCES conversions_nav_test.cpp
                  LIBRARIES plexus_ros2_dds)
  plexus_add_test(NAME conversions_both_test SOURCES conversions_both_test.cpp
                  LIBRARIES plexus_ros2_dds)
endif()

# The stages (ros2_topic_in, ros2_<kind>_out): the plugin module over the same library.
plexus_add_plugin(NAME ros2 SOURCES ros2_stages.cpp LIBRARIES plexus_ros2_dds)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME ros2_stages_test SOURCES ros2_stages_test.cpp LIBRARIES plexus_ros2_dds)
  plexus_add_test(NAME ros2_topic_in_test SOURCES ros2_topic_in_test.cpp
                  LIBRARIES plexus_ros2_dds)
endif()
