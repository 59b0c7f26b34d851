# Embedding lumis in an outside project: build this folder against an installed SDK with
#   cmake -S samples/embedding -B build-embed -DCMAKE_PREFIX_PATH=<lumis install prefix>
cmake_minimum_required(VERSION 3.25)
project(lumis_embedding LANGUAGES CXX)
find_package(lumis 0.1 REQUIRED)
add_executable(lit_object main.cpp)
target_compile_features(lit_object PRIVATE cxx_std_20)
target_link_libraries(lit_object PRIVATE lumis::scene)
target_compile_definitions(lit_object PRIVATE LUMIS_MATERIALS_DIR="${LUMIS_MATERIALS_DIR}")

# The same models through OSG's plug-in mechanism (osgDB::readNodeFile), with lumis' plug-in.
add_executable(read_with_osgdb read_with_osgdb.cpp)
target_compile_features(read_with_osgdb PRIVATE cxx_std_20)
target_link_libraries(read_with_osgdb PRIVATE lumis::scene)
target_compile_definitions(read_with_osgdb PRIVATE LUMIS_OSG_PLUGIN_DIR="${LUMIS_OSG_PLUGIN_DIR}")
