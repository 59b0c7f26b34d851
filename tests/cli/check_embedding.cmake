# Installs the SDK into a scratch prefix, checks the installed package names no absolute path of
# this machine (it must relocate), builds samples/embedding against it out of tree with
# find_package(lumis), runs it, and reads a .glb through the installed osgDB plug-in. Invoked by
# CTest with -DBUILD=<build dir> -DSOURCE=<source dir> -DOUT=<scratch dir> -DDATA=<data dir>.
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD} --prefix ${OUT}/staging RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed: ${err}")
endif()
# The installed tree moved after installing: the package must still work (it relocates).
file(RENAME ${OUT}/staging ${OUT}/prefix)
# The package config and targets: dependencies come from find_dependency and imported targets,
# never as /usr/lib/... or /usr/include paths of the machine that built the SDK.
file(GLOB package_files ${OUT}/prefix/lib*/cmake/lumis/*.cmake)
if(NOT package_files)
  message(FATAL_ERROR "no installed package config under ${OUT}/prefix/lib*/cmake/lumis")
endif()
foreach(f IN LISTS package_files)
  file(STRINGS ${f} hard_coded REGEX "/usr/(local/)?(lib|include)")
  if(hard_coded)
    message(FATAL_ERROR "${f} hard-codes paths of the build machine:\n${hard_coded}")
  endif()
endforeach()
file(GLOB glb_plugin ${OUT}/prefix/lib*/lumis/osgPlugins/osgdb_glb.so)
if(NOT glb_plugin)
  message(FATAL_ERROR "the osgdb_glb plug-in (for .glb files) is not installed")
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
# OSG itself opens .glb (and .gltf) with the installed plug-in; no lumis call involved.
foreach(model ${DATA}/models/suzanne.glb)
  execute_process(COMMAND ${OUT}/build/read_with_osgdb ${model} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "reading ${model} through the installed osgDB plug-in failed: ${out} ${err}")
  endif()
  message(STATUS "${out}")
endforeach()
