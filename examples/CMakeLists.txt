# docs/api.md's examples: built and run by the test suite, so the guide cannot rot.
add_executable(example_mission_planner mission_planner.cpp)
target_link_libraries(example_mission_planner PRIVATE tetherplan_all)
tetherplan_warnings(example_mission_planner)
if(TETHERPLAN_BUILD_TESTS)
  add_test(NAME example.mission_planner_cpp COMMAND example_mission_planner
    ${PROJECT_SOURCE_DIR}/data/paths/box_across.csv ${PROJECT_SOURCE_DIR}/data/scenes/box_across.json
    ${CMAKE_CURRENT_BINARY_DIR})
  # Every code block of docs/api.md is a region of a file here, character for character.
  add_test(NAME example.api_guide_snippets COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_snippets.py
    ${PROJECT_SOURCE_DIR}/docs/api.md ${CMAKE_CURRENT_SOURCE_DIR})
endif()
