find_package(nlohmann_json REQUIRED)
# CLI11 (Debian: libcli11-dev, header-only): only command_line.cpp includes it (command.hpp says why).
find_package(CLI11 CONFIG REQUIRED)
add_executable(lumis main.cpp command_line.cpp command_table.cpp option_values.cpp light_json.cpp
               lights_command.cpp cubemap_command.cpp sh_command.cpp live_command.cpp
               planes_command.cpp mesh_command.cpp compare_command.cpp)
target_link_libraries(lumis PRIVATE lumis::core nlohmann_json::nlohmann_json CLI11::CLI11 lumis_warnings)
# `lumis --version` and `lumis COMMAND --version` print the project's version. CLI11 is all
# inline: this file took 8.6 s to compile at -O3, 5.5 s at -O1 (parsing a command line is not hot).
set_source_files_properties(command_line.cpp PROPERTIES COMPILE_DEFINITIONS "LUMIS_VERSION=\"${PROJECT_VERSION}\""
                            COMPILE_OPTIONS "$<$<CONFIG:Release>:-O1>")
if(LUMIS_BUILD_SCENE)
  target_sources(lumis PRIVATE render_command.cpp)
  target_link_libraries(lumis PRIVATE lumis::scene)
  target_compile_definitions(lumis PRIVATE LUMIS_HAVE_SCENE LUMIS_MATERIALS_DIR="${PROJECT_SOURCE_DIR}/materials")
  # `lumis run`: a scene's Lua behaviours (lumis::lua sits on the scene layer).
  target_sources(lumis PRIVATE run_command.cpp)
  target_link_libraries(lumis PRIVATE lumis::lua)
  target_compile_definitions(lumis PRIVATE LUMIS_HAVE_LUA)
endif()
