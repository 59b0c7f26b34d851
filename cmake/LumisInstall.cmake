# `cmake --install`: the SDK libraries, their headers, the material library and a package config,
# so an outside project embeds lumis with find_package(lumis) and links lumis::core / lumis::scene.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(LUMIS_INSTALL_TARGETS lumis_core)
if(LUMIS_BUILD_SCENE)
  list(APPEND LUMIS_INSTALL_TARGETS lumis_scene lumis_osg lumis_lua)
endif()
install(TARGETS ${LUMIS_INSTALL_TARGETS} EXPORT lumisTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
# The public headers only: include/lumis/core.hpp, include/lumis/core/..., never a detail/ folder
# (internal headers; tests/api/outside_project proves an outside project cannot reach one).
install(FILES ${PROJECT_SOURCE_DIR}/sdk/lumis/core.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lumis)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/sdk/lumis/core DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lumis
        FILES_MATCHING PATTERN "*.hpp" PATTERN "detail" EXCLUDE)
if(LUMIS_BUILD_SCENE)
  install(FILES ${PROJECT_SOURCE_DIR}/sdk/lumis/scene.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lumis)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/sdk/lumis/scene DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lumis
          FILES_MATCHING PATTERN "*.hpp" PATTERN "detail" EXCLUDE)
  install(FILES ${PROJECT_SOURCE_DIR}/sdk/lumis/lua.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lumis)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/sdk/lumis/lua DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lumis
          FILES_MATCHING PATTERN "*.hpp" PATTERN "detail" EXCLUDE)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/materials/ DESTINATION ${CMAKE_INSTALL_DATADIR}/lumis/materials)
  install(TARGETS osgdb_gltf LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/lumis/osgPlugins)
  # OSG looks for osgdb_<extension>.so: .glb needs the same plug-in under that name too (as in
  # the build tree), relative so the installed tree can move.
  install(CODE "file(CREATE_LINK osgdb_gltf.so
                     \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/lumis/osgPlugins/osgdb_glb.so\" SYMBOLIC)")
endif()
install(EXPORT lumisTargets NAMESPACE lumis:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lumis)

set(LUMIS_HAS_SCENE ${LUMIS_BUILD_SCENE})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/lumisConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/lumisConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lumis
                              PATH_VARS CMAKE_INSTALL_DATADIR CMAKE_INSTALL_LIBDIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/lumisConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/lumisConfig.cmake ${PROJECT_BINARY_DIR}/lumisConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lumis)
