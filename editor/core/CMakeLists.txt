# lumis_editor_core: the editor's logic, no window and no ImGui (editor/README.md).
file(GLOB LUMIS_EDITOR_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT LUMIS_EDITOR_CORE_SOURCES)
  return()
endif()
add_library(lumis_editor_core STATIC ${LUMIS_EDITOR_CORE_SOURCES})
# Included as <editor/core/…>.
target_include_directories(lumis_editor_core PUBLIC ${PROJECT_SOURCE_DIR})
find_package(nlohmann_json REQUIRED) # material presets
target_link_libraries(lumis_editor_core PUBLIC lumis::scene lumis::lua PRIVATE nlohmann_json::nlohmann_json lumis_warnings)
target_compile_features(lumis_editor_core PUBLIC cxx_std_20)
