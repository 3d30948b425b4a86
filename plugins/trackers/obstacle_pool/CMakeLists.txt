plexus_add_plugin(NAME obstacle_pool SOURCES obstacle_pool.cpp obstacle_pool_stage.cpp)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME obstacle_pool_test SOURCES obstacle_pool_test.cpp
                  LIBRARIES plexus_obstacle_pool_objects)
  plexus_add_test(NAME obstacle_pool_stage_test SOURCES obstacle_pool_stage_test.cpp)
endif()
plexus_add_bench(NAME obstacle_pool_bench SOURCES obstacle_pool_bench.cpp
                 LIBRARIES plexus_obstacle_pool_objects)
