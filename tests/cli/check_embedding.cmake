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

# Only public headers are installed: no detail/ folder, and an outside project that includes a
# detail header by accident fails to compile on that very header.
file(GLOB_RECURSE installed_headers ${OUT}/prefix/include/*)
set(installed_detail ${installed_headers})
list(FILTER installed_detail INCLUDE REGEX "/detail/")
if(installed_detail)
  message(FATAL_ERROR "internal headers are installed: ${installed_detail}")
endif()
if(NOT EXISTS ${OUT}/prefix/include/lumis/core.hpp OR NOT EXISTS ${OUT}/prefix/include/lumis/scene.hpp)
  message(FATAL_ERROR "the umbrella headers <lumis/core.hpp> and <lumis/scene.hpp> are not installed")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE}/tests/api/outside_project -B ${OUT}/outside -DCMAKE_PREFIX_PATH=${OUT}/prefix
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the outside project failed:\n${out}\n${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${OUT}/outside --target umbrellas RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the installed public headers do not compile on their own (<lumis/core.hpp>, <lumis/scene.hpp>):\n${out}\n${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${OUT}/outside --target reach_detail RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "an outside project compiled <lumis/core/lights/detail/detectors.hpp>: internal headers are reachable")
endif()
# GCC: "…detectors.hpp: No such file or directory"; clang: "'…detectors.hpp' file not found".
if(NOT "${out}${err}" MATCHES "lumis/core/lights/detail/detectors.hpp'?:? (No such file|file not found)")
  message(FATAL_ERROR "reach_detail failed, but not because the detail header is missing:\n${out}\n${err}")
endif()
message(STATUS "outside project: the umbrellas compile, a detail header is unreachable")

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
