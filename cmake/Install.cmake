include(CMakePackageConfigHelpers)

install(TARGETS tetherplan_model tetherplan_control tetherplan_planner tetherplan_mission tetherplan_campaign tetherplan_viewer tetherplan_all
  tetherplan_ompl tetherplan_geographiclib
  EXPORT tetherplanTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS tetherplan_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/tetherplan)
install(EXPORT tetherplanTargets NAMESPACE tetherplan:: DESTINATION ${config_dir})
configure_package_config_file(cmake/tetherplanConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/tetherplanConfig.cmake INSTALL_DESTINATION ${config_dir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/tetherplanConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tetherplanConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/tetherplanConfigVersion.cmake DESTINATION ${config_dir})
