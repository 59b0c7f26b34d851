# Speed (Google Benchmark) and speed-vs-error reports. Numbers go to docs/, never into tests.
find_package(benchmark REQUIRED)

add_executable(bench_lights bench_lights.cpp)
target_link_libraries(bench_lights PRIVATE lumis::core lumis_test_support benchmark::benchmark opencv_core lumis_warnings)

add_executable(lights_report lights_report.cpp)
target_link_libraries(lights_report PRIVATE lumis::core lumis_test_support opencv_core lumis_warnings)
target_compile_definitions(lights_report PRIVATE LUMIS_DATA_DIR="${LUMIS_DATA_DIR}")

add_executable(bench_environment bench_environment.cpp)
target_link_libraries(bench_environment PRIVATE lumis::core lumis_test_support benchmark::benchmark opencv_core
                      opencv_imgproc lumis_warnings)

add_executable(bench_stitch bench_stitch.cpp)
target_link_libraries(bench_stitch PRIVATE lumis::core lumis_test_support benchmark::benchmark opencv_core lumis_warnings)

add_executable(bench_pipeline bench_pipeline.cpp)
target_link_libraries(bench_pipeline PRIVATE lumis::core lumis_test_support benchmark::benchmark opencv_core
                      opencv_imgcodecs opencv_imgproc lumis_warnings)

add_executable(polarization_report polarization_report.cpp)
target_link_libraries(polarization_report PRIVATE lumis::core lumis_test_support opencv_core lumis_warnings)

add_executable(bench_polarization bench_polarization.cpp)
target_link_libraries(bench_polarization PRIVATE lumis::core lumis_test_support benchmark::benchmark opencv_core lumis_warnings)

add_executable(bench_planes bench_planes.cpp)
target_link_libraries(bench_planes PRIVATE lumis::core lumis_test_support benchmark::benchmark lumis_warnings)

add_executable(geometry_report geometry_report.cpp)
target_link_libraries(geometry_report PRIVATE lumis::core lumis_test_support lumis_warnings)
target_compile_definitions(geometry_report PRIVATE LUMIS_DATA_DIR="${LUMIS_DATA_DIR}")

add_executable(bench_surface bench_surface.cpp)
target_link_libraries(bench_surface PRIVATE lumis::core lumis_test_support benchmark::benchmark lumis_warnings)

# Lua behaviours (BehaviourHost running scripts/spin.lua): only with the scene layer's lumis::lua.
if(TARGET lumis_lua)
  add_executable(bench_behaviours bench_behaviours.cpp)
  target_link_libraries(bench_behaviours PRIVATE lumis::lua lumis_test_support benchmark::benchmark lumis_warnings)
  add_executable(bench_lua bench_lua.cpp)
  target_link_libraries(bench_lua PRIVATE lumis::lua lumis_test_support benchmark::benchmark lumis_warnings)
endif()

# The AR frame on the CPU renderer (LiveArScene, samples/ar_room): only with the scene layer.
if(TARGET lumis_scene)
  add_executable(bench_ar_frame bench_ar_frame.cpp)
  target_link_libraries(bench_ar_frame PRIVATE lumis::scene benchmark::benchmark lumis_warnings)
  target_compile_definitions(bench_ar_frame PRIVATE LUMIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
