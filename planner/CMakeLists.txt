# tetherplan::planner — input paths and scenes, waypoint spacing, the plan format, and planning
# in tether coordinates (OMPL), density optimisation (Ipopt) and tuning (NLopt).
# The shipped prediction models (data/models/, made by `tetherplan calibrate`) are embedded in
# the library, so that an installed package and the Python module find them; a build without
# them embeds empty text and plans calibrate per plan (docs/optimizer.md).
set(models_cpp ${CMAKE_CURRENT_BINARY_DIR}/shipped_models.cpp)
set(model_items "")
set(model_files "")
foreach(kind kinematic dynamic)
  set(file ${PROJECT_SOURCE_DIR}/data/models/${kind}.json)
  if(NOT EXISTS ${file})
    set(file ${CMAKE_CURRENT_BINARY_DIR}/no_${kind}_model.json)
    file(WRITE ${file} "")
  endif()
  string(SUBSTRING ${kind} 0 1 first)
  string(TOUPPER ${first} first)
  string(SUBSTRING ${kind} 1 -1 rest)
  list(APPEND model_items "k${first}${rest}Model=${file}")
  list(APPEND model_files ${file})
endforeach()
string(REPLACE ";" "|" model_items "${model_items}")
add_custom_command(OUTPUT ${models_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUT=${models_cpp} -DNAMESPACE=tetherplan::planner::embedded
    "-DITEMS=${model_items}" -P ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  DEPENDS ${model_files} ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  COMMENT "Embedding the shipped prediction models" VERBATIM)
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
  src/contact_chain.cpp
  src/contact_plan.cpp
  src/flight_judgement.cpp
  src/flight_batch.cpp
  src/safety_flights.cpp
  src/reference.cpp
  src/safety_verification.cpp
  src/optimizer/prediction_model.cpp
  src/optimizer/leg_network.cpp
  src/optimizer/plant_aware_model.cpp
  ${models_cpp}
  src/optimizer/spacing_problem.cpp
  src/optimizer/ipopt_solver.cpp
  src/optimizer/nlopt_global.cpp
  src/optimizer/optimizer.cpp
  src/optimizer/tuning.cpp)
target_link_libraries(tetherplan_planner
  PUBLIC tetherplan_control
  PRIVATE nlohmann_json::nlohmann_json tetherplan_ompl PkgConfig::IPOPT NLopt::nlopt_cxx)
