# lumis-editor: GLFW window, Dear ImGui 1.86 (Debian's static archive holds the GLFW and
# OpenGL3 backends) and OpenSceneGraph drawing the viewport, over lumis_editor_core.
file(GLOB LUMIS_EDITOR_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT LUMIS_EDITOR_APP_SOURCES OR NOT TARGET lumis_editor_core)
  return()
endif()
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
add_executable(lumis-editor ${LUMIS_EDITOR_APP_SOURCES})
# The SDK renders through its own EGL context; the app releases it around each call
# (offscreen_scope.hpp), hence EGL here too.
target_link_libraries(lumis-editor PRIVATE lumis_editor_core PkgConfig::IMGUI glfw OpenGL::GL OpenGL::EGL lumis_warnings)
# Where the app finds the material library, the behaviour library and the preview's shader ball
# (this checkout; an installed editor would point at the installed share/ folder).
target_compile_definitions(lumis-editor PRIVATE
  LUMIS_EDITOR_MATERIALS_DIR="${PROJECT_SOURCE_DIR}/materials"
  LUMIS_EDITOR_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts"
  LUMIS_EDITOR_DATA_DIR="${LUMIS_DATA_DIR}")
