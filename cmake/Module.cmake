# tetherplan_add_module(NAME SOURCES ...): one static library per folder, exported as
# tetherplan::NAME, with its public headers under NAME/include/tetherplan/NAME/.
function(tetherplan_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion $<$<BOOL:${TETHERPLAN_WERROR}>:-Werror>)
endfunction()

function(tetherplan_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES" ${ARGN})
  set(target tetherplan_${name})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(tetherplan::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME tetherplan_${name}
    POSITION_INDEPENDENT_CODE ON)
  target_compile_features(${target} PUBLIC cxx_std_17)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  tetherplan_warnings(${target})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
