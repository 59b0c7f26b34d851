# What the commands write (docs/rendering.md, "Outputs"): no output replaces an input; every
# write is atomic and checked, so under a file-size limit (`prlimit --fsize`, SIGXFSZ ignored)
# a command exits non-zero naming the file and the previous output stays byte for byte; --out is
# checked before any work (/dev/full, a missing folder, an unknown extension); progress shows on
# a terminal only. Invoked by CTest with -DLUMIS=<binary> -DFIXTURE=<geometry_fixture>
# -DDATA=<data dir> -DOUT=<scratch dir> [-DSCENE=<samples/ar_room/scene.json> when built with the scene layer].
include(${CMAKE_CURRENT_LIST_DIR}/check_light_json_cli.cmake)
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})

# expect_exit(CODE TEXT command...): the command exits CODE and its stderr contains TEXT.
function(expect_exit code text)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
  if(NOT "${rc}" STREQUAL "${code}")
    message(FATAL_ERROR "${ARGN}\n  expected exit ${code}, got '${rc}':\n${e}${o}")
  endif()
  string(FIND "${e}" "${text}" at)
  if(at LESS 0)
    message(FATAL_ERROR "${ARGN}\n  stderr should mention '${text}':\n${e}")
  endif()
  string(FIND "${e}" "unexpected error" unexpected)
  if(NOT unexpected LESS 0)
    message(FATAL_ERROR "${ARGN}\n  an input/output problem must be named, not 'unexpected':\n${e}")
  endif()
  message(STATUS "exit ${code} as expected: ${e}")
endfunction()

function(expect_ok)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${ARGN}\n  failed (${rc}):\n${e}")
  endif()
endfunction()

# snapshot(DIR VAR): every file in DIR (hidden temporaries included) with its SHA-256.
function(snapshot dir var)
  file(GLOB files RELATIVE ${dir} ${dir}/* ${dir}/.*)
  list(SORT files)
  set(s "")
  foreach(f ${files})
    if(NOT IS_DIRECTORY ${dir}/${f})
      file(SHA256 ${dir}/${f} h)
      string(APPEND s "${f}=${h}\n")
    endif()
  endforeach()
  set(${var} "${s}" PARENT_SCOPE)
endfunction()

function(expect_same_snapshot dir before what)
  snapshot(${dir} after)
  if(NOT "${before}" STREQUAL "${after}")
    message(FATAL_ERROR "${what}: the old files in ${dir} must be kept byte for byte\nbefore:\n${before}after:\n${after}")
  endif()
endfunction()

# --- cubemap: a failed write leaves the whole old set --------------------------------------
expect_ok(${LUMIS} cubemap ${DATA}/panoramas/seam_lamp.png --size 16 --out ${OUT}/cube_ldr --cross)
snapshot(${OUT}/cube_ldr before)
expect_exit(1 ${OUT}/cube_ldr/ prlimit --fsize=2048 ${LUMIS} cubemap ${DATA}/panoramas/seam_lamp.png --size 256 --out ${OUT}/cube_ldr --cross)
expect_same_snapshot(${OUT}/cube_ldr "${before}" "cubemap (PNG) under a file-size limit")

expect_ok(${LUMIS} cubemap ${DATA}/panoramas/seam_lamp.exr --size 16 --out ${OUT}/cube_hdr --cross)
snapshot(${OUT}/cube_hdr before)
# Above the input (983 kB, which OpenCV decodes through a temporary file), below the 2.4 MB cross.
# OpenCV leaves its temporary behind when that write fails: keep it in the scratch folder.
file(MAKE_DIRECTORY ${OUT}/opencv_tmp)
expect_exit(1 ${OUT}/cube_hdr/ ${CMAKE_COMMAND} -E env OPENCV_TEMP_PATH=${OUT}/opencv_tmp prlimit --fsize=1200000 ${LUMIS} cubemap ${DATA}/panoramas/seam_lamp.exr --size 256 --out ${OUT}/cube_hdr --cross)
expect_same_snapshot(${OUT}/cube_hdr "${before}" "cubemap (EXR) under a file-size limit")

# The face-size limit, and a face that would replace the input panorama.
expect_exit(2 "4096" ${LUMIS} cubemap ${DATA}/panoramas/seam_lamp.png --size 8192 --out ${OUT}/cube_big)
file(MAKE_DIRECTORY ${OUT}/cube_in)
file(COPY_FILE ${DATA}/panoramas/seam_lamp.png ${OUT}/cube_in/px.png)
file(SHA256 ${OUT}/cube_in/px.png pano_hash)
expect_exit(2 "would replace the input panorama" ${LUMIS} cubemap ${OUT}/cube_in/px.png --size 8 --out ${OUT}/cube_in/.)
file(SHA256 ${OUT}/cube_in/px.png pano_after)
if(NOT pano_hash STREQUAL pano_after)
  message(FATAL_ERROR "cubemap replaced its own input panorama")
endif()
expect_exit(1 "/dev/full" ${LUMIS} cubemap ${DATA}/panoramas/seam_lamp.png --size 8 --out /dev/full)

# Progress: on a terminal (script gives the command a pty), never when stderr is a pipe.
execute_process(COMMAND script -qec "${LUMIS} cubemap ${DATA}/panoramas/seam_lamp.png --size 64 --out ${OUT}/cube_tty" /dev/null
                RESULT_VARIABLE rc OUTPUT_VARIABLE tty_out)
string(FIND "${tty_out}" "cubemap: encoding face 6/6" at)
if(NOT rc EQUAL 0 OR at LESS 0)
  message(FATAL_ERROR "cubemap on a terminal should show its progress (rc ${rc}):\n${tty_out}")
endif()
execute_process(COMMAND ${LUMIS} cubemap ${DATA}/panoramas/seam_lamp.png --size 64 --out ${OUT}/cube_pipe
                RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
if(NOT rc EQUAL 0 OR NOT e STREQUAL "")
  message(FATAL_ERROR "cubemap with stderr not a terminal must print no progress (rc ${rc}):\n${e}")
endif()

# Results on stdout are output too: a full disk is an error, not success.
execute_process(COMMAND ${LUMIS} sh ${DATA}/panoramas/seam_lamp.png --json OUTPUT_FILE /dev/full RESULT_VARIABLE rc ERROR_VARIABLE e)
string(FIND "${e}" "standard output" at)
if(NOT rc EQUAL 1 OR at LESS 0)
  message(FATAL_ERROR "lumis sh --json > /dev/full must fail naming standard output (rc ${rc}):\n${e}")
endif()

# --- frame sizes: live --size, live --render-size and render --size take the same sizes -------
foreach(option --size --render-size)
  expect_exit(2 "${option} needs WxH, each side 16 to 8192 and at most 33554432 pixels, got '8193x16'"
              ${LUMIS} live --pano-video ${OUT}/missing.avi ${option} 8193x16)
  expect_exit(2 "got '15x16'" ${LUMIS} live --pano-video ${OUT}/missing.avi ${option} 15x16)
  expect_exit(2 "got '8192x8192'" ${LUMIS} live --pano-video ${OUT}/missing.avi ${option} 8192x8192)
  # The largest sizes are accepted: the run gets as far as the missing video (exit 1).
  expect_exit(1 "missing.avi" ${LUMIS} live --pano-video ${OUT}/missing.avi ${option} 8192x4096)
endforeach()

# --- mesh: checked before the work, atomic, never over its input ----------------------------
execute_process(COMMAND ${FIXTURE} ${DATA} ${OUT} RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "geometry_fixture failed (${rc}): ${err}")
endif()
file(MAKE_DIRECTORY ${OUT}/mesh)
expect_ok(${LUMIS} mesh ${OUT}/bunny.xyz --voxel 0.03 --out ${OUT}/mesh/bunny.ply)
expect_ok(${LUMIS} mesh ${OUT}/bunny.xyz --voxel 0.03 --out ${OUT}/mesh/bunny.obj)
snapshot(${OUT}/mesh before)
expect_exit(1 ${OUT}/mesh/bunny.ply prlimit --fsize=1024 ${LUMIS} mesh ${OUT}/bunny.xyz --voxel 0.02 --out ${OUT}/mesh/bunny.ply)
expect_exit(1 ${OUT}/mesh/bunny.obj prlimit --fsize=1024 ${LUMIS} mesh ${OUT}/bunny.xyz --voxel 0.02 --out ${OUT}/mesh/bunny.obj)
expect_same_snapshot(${OUT}/mesh "${before}" "mesh under a file-size limit")
# The output is checked first: a missing cloud is not even read when --out cannot be written.
expect_exit(1 "'/dev/full': it is a character device" ${LUMIS} mesh ${OUT}/missing.xyz --out /dev/full)
expect_exit(1 ".stl" ${LUMIS} mesh ${OUT}/missing.xyz --out ${OUT}/mesh/x.stl)
expect_exit(1 "does not exist" ${LUMIS} mesh ${OUT}/missing.xyz --out ${OUT}/no_folder/x.ply)
file(COPY_FILE ${OUT}/room.ply ${OUT}/mesh/cloud.ply)
file(SHA256 ${OUT}/mesh/cloud.ply cloud_hash)
expect_exit(2 "would replace the input point cloud" ${LUMIS} mesh ${OUT}/mesh/cloud.ply --out ${OUT}/mesh/../mesh/cloud.ply)
file(SHA256 ${OUT}/mesh/cloud.ply cloud_after)
if(NOT cloud_hash STREQUAL cloud_after)
  message(FATAL_ERROR "mesh replaced its own input cloud")
endif()
if(SCENE)
  expect_ok(${LUMIS} mesh ${OUT}/bunny.xyz --voxel 0.03 --out ${OUT}/mesh/bunny.glb)
  snapshot(${OUT}/mesh before)
  expect_exit(1 ${OUT}/mesh/bunny.glb prlimit --fsize=1024 ${LUMIS} mesh ${OUT}/bunny.xyz --voxel 0.02 --out ${OUT}/mesh/bunny.glb)
  expect_same_snapshot(${OUT}/mesh "${before}" "mesh .glb under a file-size limit")
endif()

# The mesh command's help names the algorithm it runs.
execute_process(COMMAND ${LUMIS} --help OUTPUT_VARIABLE help)
execute_process(COMMAND ${LUMIS} mesh --help OUTPUT_VARIABLE mesh_help)
string(FIND "${help}${mesh_help}" "marching cubes" cubes)
string(FIND "${mesh_help}" "marching tetrahedra" tetrahedra)
if(NOT cubes LESS 0 OR tetrahedra LESS 0)
  message(FATAL_ERROR "the help must say marching tetrahedra, as the code runs:\n${help}\n${mesh_help}")
endif()

# compare: progress on a terminal, none in --json output.
execute_process(COMMAND script -qec "${LUMIS} compare ${OUT}/mesh/bunny.ply --truth ${OUT}/bunny_truth.ply --samples 20000" /dev/null
                RESULT_VARIABLE rc OUTPUT_VARIABLE tty_out)
string(FIND "${tty_out}" "compare: distances" at)
if(NOT rc EQUAL 0 OR at LESS 0)
  message(FATAL_ERROR "compare on a terminal should show its progress (rc ${rc}):\n${tty_out}")
endif()
execute_process(COMMAND script -qec "${LUMIS} compare ${OUT}/mesh/bunny.ply --truth ${OUT}/bunny_truth.ply --samples 20000 --json" /dev/null
                RESULT_VARIABLE rc OUTPUT_VARIABLE tty_out)
string(FIND "${tty_out}" "distances " at)
if(NOT rc EQUAL 0 OR NOT at LESS 0)
  message(FATAL_ERROR "compare --json must print no progress, even on a terminal (rc ${rc}):\n${tty_out}")
endif()

# --- render (scene layer) ---------------------------------------------------------------------
if(SCENE)
  # The sample scene in a folder of its own, with its assets beside it (a scene reads assets
  # from its own folder only).
  file(READ ${SCENE} scene_text)
  string(REGEX REPLACE "\"[^\"]*/(ar_room_warm_lamp_ar_bg\\.png|ar_room_warm_lamp_pano\\.exr|sphere\\.glb)\"" "\"\\1\"" scene_text
         "${scene_text}")
  file(MAKE_DIRECTORY ${OUT}/d)
  file(WRITE ${OUT}/d/scene.json "${scene_text}")
  foreach(asset ar/ar_room_warm_lamp_ar_bg.png ar/ar_room_warm_lamp_pano.exr models/sphere.glb)
    get_filename_component(name ${asset} NAME)
    file(COPY_FILE ${DATA}/${asset} ${OUT}/d/${name})
  endforeach()
  file(SHA256 ${OUT}/d/scene.json scene_hash)
  # The same scene with an 8-bit panorama: OpenCV 4.6 decodes EXR through a temporary file of its
  # own, which a file-size limit would stop before lumis writes anything.
  file(COPY_FILE ${DATA}/panoramas/two_lamps_warm_cool.png ${OUT}/d/pano_ldr.png)
  string(REPLACE "ar_room_warm_lamp_pano.exr" "pano_ldr.png" ldr_text "${scene_text}")
  file(WRITE ${OUT}/d/scene_ldr.json "${ldr_text}")

  # --out d/scene.png would write its estimate to d/scene.json: the input scene.
  expect_exit(2 "would replace the input scene" ${LUMIS} render ${OUT}/d/scene.json --out ${OUT}/d/scene.png --size 32x18)
  file(SHA256 ${OUT}/d/scene.json scene_after)
  if(NOT scene_hash STREQUAL scene_after OR EXISTS ${OUT}/d/scene.png)
    message(FATAL_ERROR "render must not replace its input scene, nor write anything when it refuses")
  endif()
  # A folder as the scene: the file problem is named, not a stream error.
  expect_exit(1 "${OUT}/d" ${LUMIS} render ${OUT}/d --out ${OUT}/x.png)
  expect_exit(1 "'/dev/full': it is a character device" ${LUMIS} render ${OUT}/missing.json --out /dev/full)
  expect_exit(1 ".tga" ${LUMIS} render ${OUT}/d/scene.json --out ${OUT}/x.tga)
  expect_exit(1 "does not exist" ${LUMIS} render ${OUT}/d/scene.json --out ${OUT}/no_folder/x.png)
  expect_exit(2 "8192" ${LUMIS} render ${OUT}/d/scene.json --out ${OUT}/x.png --size 8193x16)
  expect_exit(2 "--size needs WxH, each side 16 to 8192 and at most 33554432 pixels, got '8192x8192'"
              ${LUMIS} render ${OUT}/d/scene.json --out ${OUT}/x.png --size 8192x8192)
  expect_exit(2 "got '15x16'" ${LUMIS} render ${OUT}/d/scene.json --out ${OUT}/x.png --size 15x16)

  # The frame and its estimate are written together; a failed write keeps the old pair.
  file(MAKE_DIRECTORY ${OUT}/r)
  expect_ok(${LUMIS} render ${OUT}/d/scene.json --out ${OUT}/r/frame.png --size 64x36)
  if(NOT EXISTS ${OUT}/r/frame.png OR NOT EXISTS ${OUT}/r/frame.json)
    message(FATAL_ERROR "render should write frame.png and frame.json")
  endif()
  file(READ ${OUT}/r/frame.json estimate)
  string(FIND "${estimate}" "null" null_at)
  if(NOT null_at LESS 0)
    message(FATAL_ERROR "the estimate JSON must never hold null where a number belongs:\n${estimate}")
  endif()
  # Its lights in the one schema of docs/lights.md, untracked (a still frame).
  expect_light_schema("${estimate}" "lumis render's light estimate" lights 0)
  string(JSON id GET "${estimate}" lights 0 id)
  if(NOT id EQUAL 0)
    message(FATAL_ERROR "a still frame's lights are not tracked (id 0), got ${id}:\n${estimate}")
  endif()
  snapshot(${OUT}/r before)
  expect_exit(1 ${OUT}/r/frame prlimit --fsize=256 ${LUMIS} render ${OUT}/d/scene_ldr.json --out ${OUT}/r/frame.png --size 128x72)
  expect_same_snapshot(${OUT}/r "${before}" "render under a file-size limit")

  # live --render-out: never into the folder an input image sequence is read from.
  file(MAKE_DIRECTORY ${OUT}/seq)
  file(COPY_FILE ${DATA}/ar/ar_room_warm_lamp_pano.exr ${OUT}/seq/frame_00000.exr)
  expect_exit(2 "input image sequence" ${LUMIS} live --pano-video ${OUT}/seq --scene ${OUT}/d/scene.json --render-out ${OUT}/seq --frames 1 --quiet)
  expect_exit(1 "/dev/full" ${LUMIS} live --pano-video ${OUT}/seq --scene ${OUT}/d/scene.json --render-out /dev/full --frames 1 --quiet)
  expect_exit(2 "--render-size" ${LUMIS} live --pano-video ${OUT}/seq --scene ${OUT}/d/scene.json --render-size 16384x16 --frames 1)
  # A frame that cannot be written stops the run with its name; the old frame stays.
  file(MAKE_DIRECTORY ${OUT}/frames)
  expect_ok(${LUMIS} live --pano-video ${OUT}/d/pano_ldr.png --scene ${OUT}/d/scene_ldr.json --render-out ${OUT}/frames
            --render-size 64x36 --frames 1 --quiet)
  snapshot(${OUT}/frames before)
  expect_exit(1 ${OUT}/frames/frame_00000.png prlimit --fsize=256 ${LUMIS} live --pano-video ${OUT}/d/pano_ldr.png
              --scene ${OUT}/d/scene_ldr.json --render-out ${OUT}/frames --render-size 128x72 --frames 1 --quiet)
  expect_same_snapshot(${OUT}/frames "${before}" "live --render-out under a file-size limit")
endif()
message(STATUS "lumis outputs: OK")
