# An outside project against an installed lumis (tests/cli/check_embedding.cmake builds it):
# `umbrellas` includes <lumis/core.hpp>, <lumis/scene.hpp> and <lumis/lua.hpp>, so every installed header compiles
# with what find_package(lumis) gives; `reach_detail` includes an internal header and must fail.
cmake_minimum_required(VERSION 3.25)
project(lumis_outside LANGUAGES CXX)
find_package(lumis 0.1 REQUIRED)
add_executable(umbrellas umbrellas.cpp)
target_compile_features(umbrellas PRIVATE cxx_std_20)
target_link_libraries(umbrellas PRIVATE lumis::scene lumis::lua)
add_executable(reach_detail EXCLUDE_FROM_ALL reach_detail.cpp)
target_compile_features(reach_detail PRIVATE cxx_std_20)
target_link_libraries(reach_detail PRIVATE lumis::scene)
