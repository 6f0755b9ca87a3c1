# tetherplan::campaign — Monte Carlo campaigns: a campaign file expanded into a numbered list of
# flights (paths, controllers, spacings, plants, trials), flown in any slice (shards, MPI ranks,
# resumed runs), one CSV row per flight, and the summary those rows give.
tetherplan_add_module(campaign SOURCES
  src/campaign.cpp
  src/flights.cpp
  src/summary.cpp
  src/suites.cpp
  src/shards.cpp
  src/campaign_directory.cpp
  src/campaign_figures.cpp
  src/suite_report.cpp
  src/paper_suite.cpp
  src/optimizer_suite.cpp
  src/safety_suite.cpp
  src/calibration.cpp)
target_link_libraries(tetherplan_campaign PUBLIC tetherplan_planner PRIVATE tetherplan_viewer nlohmann_json::nlohmann_json)
target_include_directories(tetherplan_campaign PRIVATE ${PROJECT_BINARY_DIR}/include)  # version.hpp (the manifest)
