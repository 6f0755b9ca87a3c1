# tetherplan::control — the paper's two motion primitives (position control, Eq. 3-5; velocity
# control, Eq. 6-10), the composite executor and waypoint sequencing, closed-loop flights in the
# plant, and the metrics a flight is judged by.
tetherplan_add_module(control SOURCES
  src/waypoint.cpp
  src/rate_limits.cpp
  src/position_controller.cpp
  src/velocity_controller.cpp
  src/executor.cpp
  src/flight.cpp
  src/metrics.cpp)
target_link_libraries(tetherplan_control PUBLIC tetherplan_model Threads::Threads)
