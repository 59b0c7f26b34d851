find_package(nlohmann_json REQUIRED)
add_executable(lumis main.cpp lights_command.cpp cubemap_command.cpp sh_command.cpp)
target_link_libraries(lumis PRIVATE lumis::core nlohmann_json::nlohmann_json lumis_warnings)
