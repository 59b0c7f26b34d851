# lumis::scene — OpenSceneGraph nodes, rendering and glTF on top of lumis::core.
find_package(OpenSceneGraph 3.6 REQUIRED COMPONENTS osgDB osgViewer osgGA osgUtil osgText)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(TinyGLTF REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(nlohmann_json REQUIRED)
pkg_check_modules(STB REQUIRED stb)

# Debian's OSG gives variables, not targets: one interface target for all of lumis. Installed,
# it names lumis::OpenSceneGraph, which lumisConfig.cmake makes from the consumer's own
# find_dependency(OpenSceneGraph), so the package holds no absolute path of this machine.
add_library(lumis_osg INTERFACE)
target_include_directories(lumis_osg SYSTEM INTERFACE "$<BUILD_INTERFACE:${OPENSCENEGRAPH_INCLUDE_DIRS}>")
target_link_libraries(lumis_osg INTERFACE "$<BUILD_INTERFACE:${OPENSCENEGRAPH_LIBRARIES}>"
                      "$<INSTALL_INTERFACE:lumis::OpenSceneGraph>" OpenGL::GL)

# One folder per capability; every source in it (and in its detail/) belongs to the library.
set(LUMIS_SCENE_CAPABILITIES render gltf materials nodes composite ar live document view)
set(LUMIS_SCENE_SOURCES)
foreach(capability IN LISTS LUMIS_SCENE_CAPABILITIES)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${capability}/*.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/${capability}/detail/*.cpp)
  list(APPEND LUMIS_SCENE_SOURCES ${sources})
endforeach()
# The OSG plug-in is its own module (below), not part of the library.
list(REMOVE_ITEM LUMIS_SCENE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/gltf/reader_writer_gltf.cpp)

add_library(lumis_scene ${LUMIS_SCENE_SOURCES})
add_library(lumis::scene ALIAS lumis_scene)
target_include_directories(lumis_scene PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/sdk> $<INSTALL_INTERFACE:include>)
set_target_properties(lumis_scene PROPERTIES EXPORT_NAME scene)
set_target_properties(lumis_osg PROPERTIES EXPORT_NAME osg)
target_link_libraries(lumis_scene
  PUBLIC lumis::core lumis_osg
  PRIVATE OpenGL::EGL TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json $<BUILD_INTERFACE:lumis_warnings>)
# tiny_gltf.h includes the stb headers; only the loader's TU sees it.
set_source_files_properties(gltf/gltf_loader.cpp PROPERTIES INCLUDE_DIRECTORIES "${STB_INCLUDE_DIRS}")

# `osgviewer model.glb` through OSG's plug-in mechanism.
add_library(osgdb_gltf MODULE gltf/reader_writer_gltf.cpp)
target_link_libraries(osgdb_gltf PRIVATE lumis_scene lumis_warnings)
set_target_properties(osgdb_gltf PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/osgPlugins)
# OSG looks for osgdb_<extension>.so: .glb files need the same plug-in under that name too.
add_custom_command(TARGET osgdb_gltf POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE_NAME:osgdb_gltf> ${PROJECT_BINARY_DIR}/osgPlugins/osgdb_glb.so)
