# The lumis editor (docs/editor.md): editor/core is its logic as a library without a window
# (sessions, selection, picking, gizmo maths, autosave and recovery, panel models), unit-tested in
# tests/editor/; editor/app is the lumis-editor application (GLFW + Dear ImGui 1.86 + OSG).
# Both stand on lumis::scene and lumis::lua, so they need the scene layer.
option(LUMIS_BUILD_EDITOR "Build the editor (editor/): its library, and lumis-editor when ImGui and GLFW are found" ON)
if(NOT LUMIS_BUILD_SCENE OR NOT LUMIS_BUILD_EDITOR)
  return()
endif()
add_subdirectory(core)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI IMPORTED_TARGET imgui)
find_package(glfw3 3.3 QUIET)
if(IMGUI_FOUND AND glfw3_FOUND)
  add_subdirectory(app)
  set(LUMIS_HAVE_EDITOR_APP ON CACHE INTERNAL "lumis-editor is built")
else()
  message(STATUS "lumis: lumis-editor is not built (needs libimgui-dev and libglfw3-dev; tools/setup.sh installs them)")
  set(LUMIS_HAVE_EDITOR_APP OFF CACHE INTERNAL "lumis-editor is built")
endif()
