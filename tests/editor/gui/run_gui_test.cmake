# editor.gui (tests/editor/gui/CMakeLists.txt): lumis-editor under Xvfb on a copy of the test
# room plays edit_room.input, then this checks what it saved and its screenshots.
# -DEDITOR, -DIMAGE_DIFF, -DSOURCE_DIR, -DWORK_DIR. Set -DUPDATE_REFERENCES=ON to copy the new
# screenshots over the references (then look at them before committing).
cmake_minimum_required(VERSION 3.20) # string(JSON), and if() without variable re-expansion
find_program(XVFB_RUN xvfb-run)
if(NOT XVFB_RUN)
  message("editor.gui SKIPPED: xvfb-run is not installed (Debian: apt-get install xvfb xauth; tools/setup.sh installs them)")
  return()
endif()

set(GUI_DIR ${SOURCE_DIR}/tests/editor/gui)
set(ROOM ${WORK_DIR}/room)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${ROOM})
configure_file(${GUI_DIR}/room.json ${ROOM}/scene.json COPYONLY)
file(CREATE_LINK ${SOURCE_DIR}/data ${ROOM}/data SYMBOLIC)

execute_process(
  COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x720x24" ${EDITOR} ${ROOM}/scene.json --size 1280x720
          --script-input ${GUI_DIR}/edit_room.input --screenshot-dir ${WORK_DIR}/shots
          --timing-out ${WORK_DIR}/timing.json
  WORKING_DIRECTORY ${WORK_DIR}
  RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE errors TIMEOUT 500)
message("${output}${errors}")
if(NOT result EQUAL 0)
  message(FATAL_ERROR "lumis-editor exited with '${result}' playing edit_room.input")
endif()

# ---- The saved scene
file(READ ${ROOM}/scene.json scene)
string(JSON node_count LENGTH "${scene}" nodes)
set(sphere "")
set(copy "")
math(EXPR last "${node_count} - 1")
foreach(i RANGE ${last})
  string(JSON name GET "${scene}" nodes ${i} name)
  if(name STREQUAL "sphere")
    string(JSON sphere GET "${scene}" nodes ${i})
  elseif(name STREQUAL "sphere 2")
    string(JSON copy GET "${scene}" nodes ${i})
  endif()
endforeach()
if(sphere STREQUAL "")
  message(FATAL_ERROR "the saved scene has no node 'sphere':\n${scene}")
endif()

# Compares a number of the saved JSON with an expected value or range.
function(expect_between json what low high)
  string(JSON value GET "${json}" ${what})
  if(value LESS ${low} OR value GREATER ${high})
    string(REPLACE ";" "." path "${what}")
    message(FATAL_ERROR "saved ${path} is ${value}, expected it in [${low}, ${high}]")
  endif()
endfunction()

# The gizmo dragged the sphere along +X (it started at 0.3, 0.5, 0.0): Y and Z stay.
expect_between("${sphere}" "transform;position;0" 0.40 2.0)
expect_between("${sphere}" "transform;position;1" 0.499999 0.500001)
expect_between("${sphere}" "transform;position;2" -0.000001 0.000001)
# The roughness drag was undone: the value is the file's again.
expect_between("${sphere}" "material;parameters;roughness;0" 0.299999 0.300001)
expect_between("${sphere}" "material;parameters;ior;0" 1.499999 1.500001)
# The script is attached, as a file of the scene's own folder (copied from the library).
string(JSON script_path GET "${sphere}" script path)
if(NOT script_path STREQUAL "scripts/spin.lua")
  message(FATAL_ERROR "the sphere's script is '${script_path}', expected scripts/spin.lua")
endif()
if(NOT EXISTS ${ROOM}/scripts/spin.lua)
  message(FATAL_ERROR "attaching spin.lua did not copy it into the scene's scripts/ folder")
endif()
# The copy (Ctrl+D after the first frames, a node the view had never drawn) moved along +Y.
if(copy STREQUAL "")
  message(FATAL_ERROR "the saved scene has no 'sphere 2' (the duplicate):\n${scene}")
endif()
expect_between("${copy}" "transform;position;1" 0.56 2.0)
# The lamp is pinned where the detector found it (the light panel's pin, saved in the settings).
string(JSON pin_count ERROR_VARIABLE no_pins LENGTH "${scene}" settings estimate light_pins)
if(no_pins OR NOT pin_count EQUAL 1)
  message(FATAL_ERROR "the saved scene should hold one light pin (settings.estimate.light_pins):\n${scene}")
endif()
string(JSON pin GET "${scene}" settings estimate light_pins 0)
string(JSON pin_suppress GET "${pin}" suppress)
if(pin_suppress)
  message(FATAL_ERROR "the pin should hold the lamp, not suppress it: ${pin}")
endif()
expect_between("${pin}" "irradiance" 0.01 1000.0)

# ---- The screenshots
foreach(shot viewport preview preview_ior)
  if(NOT EXISTS ${WORK_DIR}/shots/${shot}.png)
    message(FATAL_ERROR "the input script wrote no ${shot}.png")
  endif()
endforeach()
# The preview follows the slider: the dragged index of refraction looks different from the
# restored one (0.6 of 255 over the whole picture, the ball a third of it; a redraw of the same
# material gives 0.000). Not the roughness: renderArScene draws fresnel at roughness 0 and 1 alike.
execute_process(COMMAND ${IMAGE_DIFF} ${WORK_DIR}/shots/preview_ior.png ${WORK_DIR}/shots/preview.png 0.2
                RESULT_VARIABLE same OUTPUT_VARIABLE diff_text)
message("${diff_text}")
if(same EQUAL 0)
  message(FATAL_ERROR "the material preview did not change while the roughness slider moved")
endif()
if(UPDATE_REFERENCES)
  foreach(shot viewport preview)
    configure_file(${WORK_DIR}/shots/${shot}.png ${GUI_DIR}/reference_${shot}.png COPYONLY)
  endforeach()
  message("references updated: look at ${GUI_DIR}/reference_*.png")
endif()
# llvmpipe draws the same on every machine up to rounding and its rasteriser's thread split.
foreach(shot viewport preview)
  execute_process(COMMAND ${IMAGE_DIFF} ${WORK_DIR}/shots/${shot}.png ${GUI_DIR}/reference_${shot}.png 3.0
                  RESULT_VARIABLE differs OUTPUT_VARIABLE diff_text ERROR_VARIABLE diff_errors)
  message("${diff_text}${diff_errors}")
  if(NOT differs EQUAL 0)
    message(FATAL_ERROR "${shot}.png differs from tests/editor/gui/reference_${shot}.png beyond the tolerance")
  endif()
endforeach()
file(READ ${WORK_DIR}/timing.json timing)
message("frame times: ${timing}")
