# The `plexus` executable. It finds its plugins relative to its own location
# (<exe>/../lib/plexus/plugins), in the build tree and when installed.
add_executable(plexus_cli main.cpp commands.cpp compare.cpp describe.cpp)
set_target_properties(plexus_cli PROPERTIES
  OUTPUT_NAME plexus
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
target_link_libraries(plexus_cli PRIVATE plexus::plexus nlohmann_json::nlohmann_json
  opencv_core opencv_imgproc opencv_imgcodecs)
install(TARGETS plexus_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
