include(GoogleTest)

# One test executable per module folder, mirroring the source tree.
function(tetherplan_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  tetherplan_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST
    PROPERTIES ENVIRONMENT "TETHERPLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

tetherplan_test(model_tests
  SOURCES model/kinematics_test.cpp model/polyline_test.cpp model/plant_test.cpp model/dynamic_plant_test.cpp model/plant_params_test.cpp
          model/plant_band_test.cpp model/text_test.cpp model/tether_chain_test.cpp model/alloc_counter.cpp
  LIBS tetherplan::model)
tetherplan_test(control_tests
  SOURCES control/position_controller_test.cpp control/velocity_controller_test.cpp
          control/executor_test.cpp control/flight_test.cpp control/metrics_test.cpp control/parallel_test.cpp
          model/alloc_counter.cpp
  LIBS tetherplan::control)
tetherplan_test(planner_tests
  SOURCES planner/path_io_test.cpp planner/spacing_test.cpp planner/scene_test.cpp planner/plan_test.cpp
          planner/motion_validity_test.cpp planner/tether_space_test.cpp planner/detour_test.cpp
          planner/optimizer_test.cpp planner/tuning_test.cpp planner/flight_judgement_test.cpp
          planner/apex_flight_test.cpp planner/slack_flight_test.cpp planner/safety_test.cpp planner/flight_batch_test.cpp planner/plan_stages_test.cpp
          planner/plant_aware_model_test.cpp planner/contact_chain_test.cpp planner/contact_plan_test.cpp
  LIBS tetherplan::planner tetherplan_ompl)
# The OMPL adapters are private to the planner; their tests reach into planner/src/.
target_include_directories(planner_tests PRIVATE ${PROJECT_SOURCE_DIR}/planner/src)
tetherplan_test(mission_tests
  SOURCES mission/export_test.cpp
  LIBS tetherplan::mission nlohmann_json::nlohmann_json)
tetherplan_test(campaign_tests
  SOURCES campaign/campaign_test.cpp campaign/campaign_directory_test.cpp campaign/paper_suite_test.cpp
          campaign/safety_suite_test.cpp campaign/calibration_test.cpp
  LIBS tetherplan::campaign)
tetherplan_test(viewer_tests
  SOURCES viewer/view_page_test.cpp
  LIBS tetherplan::viewer tetherplan_cli_core nlohmann_json::nlohmann_json)

# The command line as a user meets it: exit codes, error lines, no partial output, determinism.
add_test(NAME cli.contract COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/contract_test.sh
  $<TARGET_FILE:tetherplan_cli> ${PROJECT_SOURCE_DIR})

# Campaigns end to end: shards merged and MPI ranks give the bytes of one run, resume, replay.
set(campaign_mpi "")
if(TARGET tetherplan_mpi)
  set(campaign_mpi $<TARGET_FILE:tetherplan_mpi>)
endif()
add_test(NAME cli.campaign COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/campaign_test.sh
  $<TARGET_FILE:tetherplan_cli> "${campaign_mpi}" ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.campaign PROPERTIES TIMEOUT 600)

# The view page in a real browser (Debian's Chromium, headless, driven over the DevTools
# protocol): loads from file:// with no error and no request, the scene's objects, the slider, the
# pixels.  Skipped (77) where Chromium or python3-websocket is not installed.
add_test(NAME viewer.browser COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer/browser_test.sh
  $<TARGET_FILE:tetherplan_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(viewer.browser PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)

# The three.js the pages inline is the pinned package's, byte for byte (scripts/vendor_three.sh).
add_test(NAME viewer.vendored_three COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/vendor_three.sh --check)

# Issue 20: no function over 80 lines in planner/, campaign/ and cli/ (the file names each one).
add_test(NAME lint.function_length COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/long_functions.py
         ${PROJECT_SOURCE_DIR}/planner ${PROJECT_SOURCE_DIR}/campaign ${PROJECT_SOURCE_DIR}/cli)

# The installed CMake package, consumed by a tiny project (find_package(tetherplan)).
add_test(NAME install.consumer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/consume.sh
  ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/install)
set_tests_properties(install.consumer PROPERTIES TIMEOUT 600)

# The planner benchmark's OMPL log loads into ompl_benchmark_statistics' SQLite database.
if(TETHERPLAN_BUILD_BENCHMARKS)
  add_test(NAME planner.benchmark_log_loads COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/planner/benchmark_log_test.sh
    $<TARGET_FILE:tetherplan_planner_benchmark>)
  set_tests_properties(planner.benchmark_log_loads PROPERTIES TIMEOUT 300)
endif()

# Fuzz targets for every parser (tests/fuzz/).  With Clang and TETHERPLAN_BUILD_FUZZERS=ON they are
# libFuzzer binaries (scripts/fuzz.sh runs them); otherwise each replays its committed seed corpus
# (data/fuzz/NAME/) as a regression test.
option(TETHERPLAN_BUILD_FUZZERS "Build libFuzzer targets (Clang only)" OFF)
foreach(target path scene plan plant mission flights)
  set(name fuzz_${target})
  if(TETHERPLAN_BUILD_FUZZERS AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    add_executable(${name} fuzz/${name}.cpp)
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${name} fuzz/${name}.cpp fuzz/replay_main.cpp)
    add_test(NAME fuzz.${target}.corpus COMMAND ${name} ${PROJECT_SOURCE_DIR}/data/fuzz/${target})
  endif()
  target_link_libraries(${name} PRIVATE tetherplan::planner tetherplan::mission tetherplan::viewer)
  tetherplan_warnings(${name})
endforeach()
