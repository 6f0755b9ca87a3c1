# tetherplan::mission — a plan for ground stations and autopilots: the reel's place on Earth
# (GeographicLib), and QGroundControl .plan, QGC WPL 110, GeoJSON and CSV export.
tetherplan_add_module(mission SOURCES
  src/reel_site.cpp
  src/export.cpp)
target_link_libraries(tetherplan_mission
  PUBLIC tetherplan_planner
  PRIVATE nlohmann_json::nlohmann_json tetherplan_geographiclib)
