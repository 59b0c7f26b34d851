# lumis::lua — the sandboxed Lua 5.4 runtime for per-node behaviours (docs/scripting.md).
# The C build of Lua on purpose (not lua5.4-c++): its errors are longjmps, which is what every
# lumis C function registered with Lua is written for — C++ objects live in an inner scope, C++
# exceptions are caught there and turned into lua_error after that scope has closed — and it is
# the build every other Debian package links, so an embedding application that also links Lua
# gets one copy with one error model. The C++ build would unwind Lua errors as exceptions through
# lumis frames instead, and mixing the two in one process is undefined.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LUA54 REQUIRED IMPORTED_TARGET lua5.4)

file(GLOB LUMIS_LUA_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/detail/*.cpp)
add_library(lumis_lua ${LUMIS_LUA_SOURCES})
add_library(lumis::lua ALIAS lumis_lua)
target_include_directories(lumis_lua PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/sdk> $<INSTALL_INTERFACE:include>)
set_target_properties(lumis_lua PROPERTIES EXPORT_NAME lua)
# Lua stays PRIVATE: no public header includes a Lua header (tests/api/check_public_headers.py).
target_link_libraries(lumis_lua PUBLIC lumis::scene PRIVATE PkgConfig::LUA54 $<BUILD_INTERFACE:lumis_warnings>)
