# Runs `lumis run` as a user would (tests/lua/scripts/: BIND's; to be registered with the CLI):
#   add_test(NAME cli.run COMMAND ${CMAKE_COMMAND} -DLUMIS=$<TARGET_FILE:lumis> -DSOURCE=${PROJECT_SOURCE_DIR}
#            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_run -DRENDER=ON -P ${CMAKE_CURRENT_SOURCE_DIR}/lua/scripts/check_run_cli.cmake)
# RENDER=ON also checks --render-out (it makes a GL context: label the test gl).
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
set(SCENE ${SOURCE}/samples/scripted_room/scene.json)

# The sample: three behaviours, no error, a summary on stderr.
execute_process(COMMAND ${LUMIS} run ${SCENE} --frames 90 RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT err MATCHES "lumis run: 90 frames of 0.03333 s in [0-9]+ ms: 3 behaviours \\(0 paused\\), [0-9]+ callbacks.*0 errors")
  message(FATAL_ERROR "lumis run on the scripted room (rc ${rc}): ${out}${err}")
endif()

# A script that prints, then fails on its second frame: the log on stdout, the error with file:line
# and traceback on stderr, every frame still run, exit code 1.
file(WRITE ${OUT}/bad/bad.lua "return { on_update = function(self, dt)\n  print('frame', time.frame())\n  if time.frame() == 2 then error('broken on purpose') end\nend }\n")
file(WRITE ${OUT}/bad/scene.json "{\"lumis_scene\": 1, \"next_id\": 2, \"settings\": {}, \"nodes\": [{\"id\": 1, \"name\": \"n\", \"script\": {\"path\": \"bad.lua\"}}]}")
execute_process(COMMAND ${LUMIS} run ${OUT}/bad/scene.json --frames 3 RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT out MATCHES "bad.lua:2: frame\t1 \\(node 1\\)\n.*bad.lua:2: frame\t2 \\(node 1\\)"
   OR NOT err MATCHES "bad.lua:3: error: broken on purpose \\(in on_update\\) \\(node 1\\)\nstack traceback:"
   OR NOT err MATCHES "3 frames of .* 1 behaviours \\(1 paused\\).* 1 errors\nlumis run: 1 script error")
  message(FATAL_ERROR "lumis run with a failing script (rc ${rc}): ${out}${err}")
endif()
# --quiet leaves the prints out, not the errors.
execute_process(COMMAND ${LUMIS} run ${OUT}/bad/scene.json --frames 3 --quiet RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT out STREQUAL "" OR NOT err MATCHES "broken on purpose")
  message(FATAL_ERROR "lumis run --quiet (rc ${rc}): '${out}' ${err}")
endif()

# Usage errors exit 2, failures 1.
foreach(case "2;--frames;0" "2;--dt;-1" "2;--render-size;64x64" "1;--render-out;${OUT}/frames")
  list(GET case 0 want)
  list(SUBLIST case 1 -1 args)
  execute_process(COMMAND ${LUMIS} run ${OUT}/bad/scene.json ${args} RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL want OR err STREQUAL "")
    message(FATAL_ERROR "lumis run ${args}: expected exit ${want} with a message, got ${rc}: ${err}")
  endif()
endforeach()
execute_process(COMMAND ${LUMIS} run ${OUT}/nothing.json RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "nothing.json")
  message(FATAL_ERROR "lumis run on a missing scene: expected exit 1 naming it, got ${rc}: ${err}")
endif()

if(RENDER)
  execute_process(COMMAND ${LUMIS} run ${SCENE} --frames 3 --render-out ${OUT}/frames --render-size 240x135
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  foreach(k 0 1 2)
    if(NOT EXISTS ${OUT}/frames/frame_0000${k}.png)
      message(FATAL_ERROR "lumis run --render-out did not write frame_0000${k}.png (rc ${rc}): ${err}")
    endif()
  endforeach()
  if(EXISTS ${OUT}/frames/frame_00003.png)
    message(FATAL_ERROR "lumis run --frames 3 wrote a fourth frame")
  endif()
endif()
message(STATUS "lumis run CLI: OK")
