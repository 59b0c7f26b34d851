# Installs the SDK into a scratch prefix, builds samples/embedding against it out of tree with
# find_package(lumis), and runs it. Invoked by CTest with -DBUILD=<build dir> -DSOURCE=<source dir>
# -DOUT=<scratch dir> -DDATA=<data dir>.
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD} --prefix ${OUT}/prefix RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed: ${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE}/samples/embedding -B ${OUT}/build -DCMAKE_PREFIX_PATH=${OUT}/prefix
                -DCMAKE_BUILD_TYPE=Release RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the embedding sample failed:\n${out}\n${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${OUT}/build RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building the embedding sample failed:\n${out}\n${err}")
endif()
execute_process(COMMAND ${OUT}/build/lit_object ${DATA}/panoramas/sun_high.exr ${DATA}/models/suzanne.glb ${OUT}/lit.png
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT EXISTS ${OUT}/lit.png)
  message(FATAL_ERROR "the embedding sample failed: ${out} ${err}")
endif()
message(STATUS "embedding sample: ${out}")
