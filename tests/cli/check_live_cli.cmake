# `lumis live` end to end: recordings with ground truth (live_fixture make), then the live
# pipeline on them as a user runs it, checked against the truth (live_fixture check).
# Invoked by CTest with -DLUMIS=<binary> -DFIXTURE=<live_fixture> -DOUT=<scratch dir>.
include(${CMAKE_CURRENT_LIST_DIR}/check_light_json_cli.cmake)
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
execute_process(COMMAND ${FIXTURE} make ${OUT} RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "live_fixture make failed (${rc}): ${err}")
endif()

function(run_live name)
  execute_process(COMMAND ${LUMIS} live ${ARGN} --stats OUTPUT_FILE ${OUT}/${name}.jsonl ERROR_VARIABLE err RESULT_VARIABLE rc)
  file(WRITE ${OUT}/${name}.stats.txt "${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "lumis live ${ARGN} failed (${rc}): ${err}")
  endif()
  message(STATUS "lumis live ${name}:\n${err}")
endfunction()

function(check name max_error latency)
  execute_process(COMMAND ${FIXTURE} check ${OUT}/truth.json ${OUT}/${name}.jsonl ${max_error} ${latency} ${ARGN}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${name}: ${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "lumis live (${name}) does not match the truth: ${out}${err}")
  endif()
endfunction()

# Raw detections: accuracy on every frame (the lamp moves 1.4° per frame, so no smoothing here).
run_live(raw --pano-video ${OUT}/pano.avi --no-filter --change-threshold 0,0)
check(raw 0.3 1 --raw)
# A dual-fisheye camera: stitched to 2048×1024 before detection.
run_live(dual --pano-video ${OUT}/dual.avi --dual-fisheye ${OUT}/dual_fisheye.yml --no-filter --change-threshold 0,0)
check(dual 0.3 1 --raw)
file(READ ${OUT}/dual.stats.txt table)
if(NOT table MATCHES "stitch +60 ")
  message(FATAL_ERROR "with --dual-fisheye every frame must be stitched:\n${table}")
endif()
# The filtered lights: one id per lamp, within 1° (the lamp's path is not a great circle: the
# filter's constant-speed model trails it by up to 0.77°), the switched-off lamp gone within
# drop_frames = 10 frames.
run_live(filtered --pano-video ${OUT}/pano.avi)
check(filtered 1.0 10)
# expect_frame_light(NAME IDS): the first light of run NAME has the one light schema
# (docs/lights.md); IDS "tracked": its tracker id > 0, "untracked": 0 (--no-filter).
function(expect_frame_light name ids)
  file(STRINGS ${OUT}/${name}.jsonl lines LIMIT_COUNT 10)
  foreach(line ${lines})
    string(JSON n LENGTH "${line}" lights)
    if(n GREATER 0)
      expect_light_schema("${line}" "lumis live (${name})" lights 0)
      string(JSON id GET "${line}" lights 0 id)
      if((ids STREQUAL "tracked" AND NOT id GREATER 0) OR (ids STREQUAL "untracked" AND NOT id EQUAL 0))
        message(FATAL_ERROR "lumis live (${name}): a light's id should be ${ids}, got ${id}:\n${line}")
      endif()
      return()
    endif()
  endforeach()
  message(FATAL_ERROR "lumis live (${name}): no light in the first frames")
endfunction()
expect_frame_light(raw untracked)
expect_frame_light(filtered tracked)
# Everything a scene can use, with the AR camera tracked from its marker.
run_live(everything --pano-video ${OUT}/pano.avi --ar-video ${OUT}/ar.avi --intrinsics ${OUT}/intrinsics.yml --uses all)
check(everything 1.0 10 --expect-pose)

# The stage table: a stage nobody consumes never runs.
file(READ ${OUT}/filtered.stats.txt table)
if(NOT table MATCHES "cube_map +0 +0 +0 " OR NOT table MATCHES "prefilter +0 +0 +0 " OR NOT table MATCHES "tracking +0 +0 +0 ")
  message(FATAL_ERROR "with only lights used, cube map, prefilter and tracking must not run:\n${table}")
endif()
file(READ ${OUT}/everything.stats.txt table)
if(table MATCHES "cube_map +0 " OR table MATCHES "tracking +0 ")
  message(FATAL_ERROR "with everything used, the cube map and tracking must run:\n${table}")
endif()

# With a scene (scene layer built): its materials decide, and the composite is written per frame.
if(SCENE)
  run_live(scene --pano-video ${OUT}/pano.avi --scene ${SCENE} --frames 3 --render-out ${OUT}/frames --render-size 160x90)
  foreach(f 00000 00001 00002)
    if(NOT EXISTS ${OUT}/frames/frame_${f}.png)
      message(FATAL_ERROR "lumis live --render-out did not write frame_${f}.png")
    endif()
  endforeach()
  file(READ ${OUT}/scene.stats.txt table)
  if(NOT table MATCHES "lights +3 " OR NOT table MATCHES "cube_map +0 +0 +0 ")
    message(FATAL_ERROR "the sample scene (diffuse) needs the lights on every frame and no cube map:\n${table}")
  endif()
endif()

# Errors a user can act on.
foreach(args "--pano-video;${OUT}/missing.avi" "--pano-device;/dev/video_lumis_missing" "--pano-video;${OUT}/pano.avi;--every;cube_map=0"
             "--pano-video;${OUT}/pano.avi;--uses;pose" "--pano-video;${OUT}/pano.avi;--bogus")
  execute_process(COMMAND ${LUMIS} live ${args} RESULT_VARIABLE r OUTPUT_VARIABLE o ERROR_VARIABLE e)
  if(r EQUAL 0 OR e STREQUAL "")
    message(FATAL_ERROR "lumis live ${args}: expected an error, got rc=${r}")
  endif()
endforeach()
