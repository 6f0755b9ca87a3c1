# tetherplan::model — tether kinematics (the paper's Eq. 1, 2, 6), polyline geometry, and the
# simulated tether plants (kinematic and dynamic) with their shared sensing, and the taut tether
# round obstacle edges (tether_chain.hpp).
tetherplan_add_module(model SOURCES
  src/error.cpp
  src/kinematics.cpp
  src/polyline.cpp
  src/tether_chain.cpp
  src/random.cpp
  src/plant_params.cpp
  src/plant_params_json.cpp
  src/tether_sensor.cpp
  src/kinematic_plant.cpp
  src/dynamic_plant.cpp
  src/plant_band.cpp
  src/file_output.cpp)
target_link_libraries(tetherplan_model PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
