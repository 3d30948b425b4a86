# The `synthetic` source: a ray-cast depth camera walking through a scene (the default demo).
plexus_add_plugin(NAME synthetic SOURCES scene.cpp synthetic_source.cpp)

if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME synthetic_test SOURCES synthetic_test.cpp
                  LIBRARIES plexus_synthetic_objects)
endif()
plexus_add_bench(NAME synthetic_bench SOURCES synthetic_bench.cpp
                 LIBRARIES plexus_synthetic_objects)
