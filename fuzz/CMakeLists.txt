# libFuzzer targets, one per loader or decoder of outside input (docs/fuzzing.md). Configured by
# -DLUMIS_BUILD_FUZZERS=ON with clang; instrumentation.cmake has already instrumented the lumis
# libraries they link. `ninja lumis_fuzzers` builds only these and what they need.
add_library(lumis_fuzz_input STATIC fuzz_input.cpp)
target_link_libraries(lumis_fuzz_input PUBLIC lumis::core PRIVATE lumis_warnings)

add_custom_target(lumis_fuzzers)

# lumis_add_fuzzer(<name> <libraries>...): fuzz_<name> from fuzz_<name>.cpp.
function(lumis_add_fuzzer name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE lumis_fuzz_input ${ARGN} lumis_warnings)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${name} PRIVATE LUMIS_DATA_DIR="${LUMIS_DATA_DIR}"
                             LUMIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(lumis_fuzzers fuzz_${name})
endfunction()

lumis_add_fuzzer(panorama lumis::core)
lumis_add_fuzzer(mesh lumis::core)
lumis_add_fuzzer(point_cloud lumis::core)
lumis_add_fuzzer(intrinsics lumis::core)
lumis_add_fuzzer(dual_fisheye lumis::core)
lumis_add_fuzzer(mjpeg lumis::core opencv_core)
lumis_add_fuzzer(yuyv lumis::core opencv_core)
if(LUMIS_BUILD_SCENE)
  lumis_add_fuzzer(gltf lumis::scene)
  lumis_add_fuzzer(scene lumis::scene)
  lumis_add_fuzzer(material lumis::scene)
endif()
