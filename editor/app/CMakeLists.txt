# lumis-editor: GLFW window, Dear ImGui 1.86 (Debian's static archive holds the GLFW and
# OpenGL3 backends) and OpenSceneGraph drawing the viewport, over lumis_editor_core.
file(GLOB LUMIS_EDITOR_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT LUMIS_EDITOR_APP_SOURCES OR NOT TARGET lumis_editor_core)
  return()
endif()
find_package(OpenGL REQUIRED)
add_executable(lumis-editor ${LUMIS_EDITOR_APP_SOURCES})
target_link_libraries(lumis-editor PRIVATE lumis_editor_core PkgConfig::IMGUI glfw OpenGL::GL lumis_warnings)
