# Included by the root CMakeLists.txt before any target when LUMIS_BUILD_FUZZERS is ON: every lumis
# library is compiled with coverage (fuzzer-no-link), AddressSanitizer and UBSan, so the fuzz
# targets see lumis' branches and its memory errors. Only the fuzz targets link libFuzzer itself.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "LUMIS_BUILD_FUZZERS needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++ "
                      "(Debian 12: clang and libclang-rt-14-dev)")
endif()
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -gline-tables-only)
add_link_options(-fsanitize=address,undefined)
# -O1 (after the build type's -O3): libFuzzer's usual level; quicker to build on 2 CI cores.
add_compile_options(-O1)
