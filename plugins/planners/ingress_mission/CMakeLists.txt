# ingress_mission: seed 002's search -> approach -> docking phases deciding Hubo's modal directives.
plexus_add_plugin(NAME ingress_mission SOURCES ingress_mission.cpp ingress_mission_stage.cpp)
if(PLEXUS_BUILD_TESTS)
  plexus_add_test(NAME ingress_mission_test SOURCES ingress_mission_test.cpp
                  LIBRARIES plexus_ingress_mission_objects)
endif()
