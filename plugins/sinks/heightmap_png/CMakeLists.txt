# The heightmap_png sink: seed 002's Figs. 5 and 7 (the heightmap with the floor rectangle,
# P_entry, the path and the costmap) as a PNG every n-th frame. The FloorRectangle port type is
# the doorway plugin's header (a plain struct; nothing of that plugin is linked).
plexus_add_plugin(NAME heightmap_png SOURCES heightmap_render.cpp heightmap_png_stage.cpp
                  LIBRARIES opencv_core opencv_imgproc opencv_imgcodecs)
target_include_directories(plexus_heightmap_png_objects
                           PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../../approximators/doorway)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME heightmap_png_test SOURCES heightmap_png_test.cpp
                  LIBRARIES plexus_heightmap_png_objects opencv_core opencv_imgcodecs)
endif()
if(PLEXUS_BUILD_TESTS)
  # The sink in pipelines/hubo.yaml (a copy in the test's folder, with a costmap and a plan),
  # run by the real CLI.
  plexus_add_test(NAME heightmap_png_hubo_test
                  SOURCES heightmap_png_hubo_test.cpp ${PROJECT_SOURCE_DIR}/tests/e2e/process.cpp
                  LIBRARIES plexus_heightmap_png_objects opencv_core opencv_imgcodecs)
  target_include_directories(heightmap_png_hubo_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/e2e)
  target_compile_definitions(heightmap_png_hubo_test
                             PRIVATE PLEXUS_EXE="$<TARGET_FILE:plexus_cli>")
  add_dependencies(heightmap_png_hubo_test plexus_cli)
endif()
