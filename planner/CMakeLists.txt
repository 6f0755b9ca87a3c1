# tetherplan::planner — input paths and scenes, waypoint spacing, the plan format, and planning
# in tether coordinates (OMPL), density optimisation (Ipopt) and tuning (NLopt).
tetherplan_add_module(planner SOURCES
  src/text_util.cpp
  src/path_io.cpp
  src/spacing.cpp
  src/scene.cpp
  src/plan.cpp
  src/planner.cpp
  src/motion_validity.cpp
  src/ompl_tether_space.cpp
  src/detour.cpp
  src/flight_judgement.cpp
  src/flight_batch.cpp
  src/safety_flights.cpp
  src/reference.cpp
  src/safety_verification.cpp
  src/optimizer/prediction_model.cpp
  src/optimizer/spacing_problem.cpp
  src/optimizer/ipopt_solver.cpp
  src/optimizer/nlopt_global.cpp
  src/optimizer/optimizer.cpp
  src/optimizer/tuning.cpp)
target_link_libraries(tetherplan_planner
  PUBLIC tetherplan_control
  PRIVATE nlohmann_json::nlohmann_json tetherplan_ompl PkgConfig::IPOPT NLopt::nlopt_cxx)
