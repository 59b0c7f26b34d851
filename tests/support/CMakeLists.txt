# Test and benchmark helpers: analytic panoramas with known lights, the ground-truth dataset.
find_package(nlohmann_json REQUIRED)
add_library(lumis_test_support STATIC synthetic_panorama.cpp light_dataset.cpp synthetic_marker.cpp)
target_include_directories(lumis_test_support PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(lumis_test_support PUBLIC lumis::core PRIVATE nlohmann_json::nlohmann_json opencv_aruco opencv_imgproc lumis_warnings)
