# lumis::scene — OpenSceneGraph nodes, rendering and glTF on top of lumis::core.
find_package(OpenSceneGraph 3.6 REQUIRED COMPONENTS osgDB osgViewer osgGA osgUtil osgShadow osgText)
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

add_library(lumis_scene
  render/headless_context.cpp
  render/offscreen_renderer.cpp
  render/pinhole_projection.cpp
  gltf/gltf_loader.cpp
  gltf/gltf_input_checks.cpp
  gltf/tangent_space.cpp
  gltf/gltf_mesh_writer.cpp
  materials/material_definition.cpp
  materials/material_program.cpp
  nodes/light_rig.cpp
  nodes/environment_probe.cpp
  nodes/shadowed_scene.cpp
  nodes/local_probe.cpp
  nodes/video_background.cpp
  nodes/shadow_catcher.cpp
  nodes/horizontal_plane.cpp
  nodes/real_scene_mesh.cpp
  composite/ar_compositor.cpp
  ar/ar_scene.cpp
  ar/json_checks.cpp
  live/live_ar_scene.cpp
)
add_library(lumis::scene ALIAS lumis_scene)
target_include_directories(lumis_scene PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/sdk> $<INSTALL_INTERFACE:include/lumis>)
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
