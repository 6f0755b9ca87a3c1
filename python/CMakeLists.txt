# The Python module `tetherplan` (pybind11), built into ${PROJECT_BINARY_DIR}/python/ and installed
# into the interpreter's dist-packages directory under the install prefix.
# NO_EXTRAS: no link-time optimisation of the static libraries (a long serial link for nothing).
pybind11_add_module(tetherplan_python NO_EXTRAS tetherplan_python.cpp)
set_target_properties(tetherplan_python PROPERTIES OUTPUT_NAME tetherplan
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(tetherplan_python PRIVATE tetherplan_all)
tetherplan_warnings(tetherplan_python)

# Debian's python3 looks in /usr/lib/python3/dist-packages and /usr/local/lib/python3.X/dist-packages.
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(python_dir lib/python3/dist-packages)
else()
  set(python_dir lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages)
endif()
set(TETHERPLAN_PYTHON_INSTALL_DIR ${python_dir} CACHE STRING
  "where the install puts the Python module, relative to the prefix")
install(TARGETS tetherplan_python LIBRARY DESTINATION ${TETHERPLAN_PYTHON_INSTALL_DIR})

if(TETHERPLAN_BUILD_TESTS)
  # pytest from Debian's python3-pytest, against the module in the build tree; no cache in the
  # source tree.
  add_test(NAME python.module
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python.module PROPERTIES TIMEOUT 600 ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;TETHERPLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR};TETHERPLAN_BIN=$<TARGET_FILE:tetherplan_cli>")
endif()

if(TETHERPLAN_BUILD_TESTS)
  # docs/api.md's Python example, run against the module in the build tree.
  add_test(NAME example.mission_planner_py
    COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/mission_planner.py
      ${PROJECT_SOURCE_DIR}/data/paths/box_across.csv ${PROJECT_SOURCE_DIR}/data/scenes/box_across.json
      $<TARGET_FILE:tetherplan_cli> ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(example.mission_planner_py PROPERTIES ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python")
endif()
