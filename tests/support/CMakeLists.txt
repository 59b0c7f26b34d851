# Test and benchmark helpers: analytic panoramas with known lights, the ground-truth dataset, synthetic
# marker views, a fake V4L2 camera, a polarized room, the AR composite's measures.
find_package(nlohmann_json REQUIRED)
add_library(lumis_test_support STATIC synthetic_panorama.cpp light_dataset.cpp synthetic_marker.cpp
            fake_v4l2_device.cpp polarized_scene.cpp ar_measures.cpp)
target_include_directories(lumis_test_support PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(lumis_test_support PUBLIC lumis::core PRIVATE nlohmann_json::nlohmann_json opencv_aruco opencv_imgcodecs
                      opencv_imgproc lumis_warnings)
# The marker tracker's test scene reports through GoogleTest assertions: for the test suites only
# (a benchmarks-only build needs no GoogleTest).
if(LUMIS_BUILD_TESTS)
  find_package(GTest REQUIRED)
  target_sources(lumis_test_support PRIVATE marker_scene.cpp)
  target_link_libraries(lumis_test_support PRIVATE GTest::gtest)
endif()
