find_package(GTest REQUIRED)

# Test-only helpers (synthetic panoramas with known lights).
add_library(lumis_test_support STATIC support/synthetic_panorama.cpp)
target_include_directories(lumis_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lumis_test_support PUBLIC lumis::core PRIVATE lumis_warnings)

file(GLOB LUMIS_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
add_executable(lumis_core_tests ${LUMIS_CORE_TESTS})
target_link_libraries(lumis_core_tests PRIVATE lumis::core lumis_test_support GTest::gtest_main
                      opencv_imgcodecs lumis_warnings)
target_compile_definitions(lumis_core_tests PRIVATE LUMIS_DATA_DIR="${LUMIS_DATA_DIR}")

include(GoogleTest)
gtest_discover_tests(lumis_core_tests DISCOVERY_TIMEOUT 60)
