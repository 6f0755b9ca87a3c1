# tetherplan::campaign — Monte Carlo campaigns: a campaign file expanded into a numbered list of
# flights (paths, controllers, spacings, plants, trials), flown in any slice (shards, MPI ranks,
# resumed runs), one CSV row per flight, and the summary those rows give.
tetherplan_add_module(campaign SOURCES
  src/campaign.cpp
  src/flights.cpp
  src/summary.cpp
  src/suites.cpp
  src/shards.cpp)
target_link_libraries(tetherplan_campaign PUBLIC tetherplan_planner PRIVATE nlohmann_json::nlohmann_json)
target_include_directories(tetherplan_campaign PRIVATE ${PROJECT_BINARY_DIR}/include)  # version.hpp (the manifest)
