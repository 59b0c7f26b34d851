find_package(GTest REQUIRED)

# Limit for the slow end-to-end scripts: the instrumented tree (ASan + UBSan, tools/test.sh
# --sanitize) runs them several times slower (cli.live took 598 s there on a loaded 2-core VM).
if(LUMIS_BUILD_FUZZERS)
  set(LUMIS_SLOW_TEST_TIMEOUT 2400)
else()
  set(LUMIS_SLOW_TEST_TIMEOUT 600)
endif()

file(GLOB LUMIS_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
add_executable(lumis_core_tests ${LUMIS_CORE_TESTS})
find_package(nlohmann_json REQUIRED)
target_link_libraries(lumis_core_tests PRIVATE lumis::core lumis_test_support GTest::gtest_main
                      opencv_imgcodecs opencv_imgproc opencv_videoio opencv_calib3d opencv_aruco
                      nlohmann_json::nlohmann_json lumis_warnings)
target_compile_definitions(lumis_core_tests PRIVATE LUMIS_DATA_DIR="${LUMIS_DATA_DIR}")

include(GoogleTest)
gtest_discover_tests(lumis_core_tests DISCOVERY_TIMEOUT 60)

# The command-line front end, as users run it.
add_test(NAME cli.lights_json COMMAND ${CMAKE_COMMAND} -DLUMIS=$<TARGET_FILE:lumis>
         -DDATA=${LUMIS_DATA_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_lights_cli.cmake)

# `lumis live` end to end on recordings with ground truth made by live_fixture.
add_executable(live_fixture tools/live_fixture.cpp)
target_link_libraries(live_fixture PRIVATE lumis::core lumis_test_support nlohmann_json::nlohmann_json
                      opencv_aruco opencv_videoio opencv_imgproc lumis_warnings)
if(LUMIS_BUILD_SCENE)
  set(LUMIS_LIVE_SCENE ${PROJECT_SOURCE_DIR}/samples/ar_room/scene.json)
endif()
add_test(NAME cli.live COMMAND ${CMAKE_COMMAND} -DLUMIS=$<TARGET_FILE:lumis> -DFIXTURE=$<TARGET_FILE:live_fixture>
         -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_live -DSCENE=${LUMIS_LIVE_SCENE}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_live_cli.cmake)
set_tests_properties(cli.live PROPERTIES TIMEOUT ${LUMIS_SLOW_TEST_TIMEOUT})

# `lumis lights` with polarized captures, a mosaic image and a filter chain.
add_executable(polarized_fixture tools/polarized_fixture.cpp)
target_link_libraries(polarized_fixture PRIVATE lumis::core lumis_test_support lumis_warnings)
add_test(NAME cli.polarization COMMAND ${CMAKE_COMMAND} -DLUMIS=$<TARGET_FILE:lumis> -DFIXTURE=$<TARGET_FILE:polarized_fixture>
         -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_polarization -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_polarization_cli.cmake)

# `lumis planes`, `lumis mesh` and `lumis compare` on a generated room and the Stanford bunny.
add_executable(geometry_fixture tools/geometry_fixture.cpp)
target_link_libraries(geometry_fixture PRIVATE lumis::core lumis_warnings)
add_test(NAME cli.geometry COMMAND ${CMAKE_COMMAND} -DLUMIS=$<TARGET_FILE:lumis> -DFIXTURE=$<TARGET_FILE:geometry_fixture>
         -DDATA=${LUMIS_DATA_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_geometry -DSCENE=${LUMIS_BUILD_SCENE} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_geometry_cli.cmake)
set_tests_properties(cli.geometry PROPERTIES TIMEOUT ${LUMIS_SLOW_TEST_TIMEOUT})
# What every command writes: atomic, checked, never over an input (tests/cli/check_outputs_cli.cmake).
add_test(NAME cli.outputs COMMAND ${CMAKE_COMMAND} -DLUMIS=$<TARGET_FILE:lumis> -DFIXTURE=$<TARGET_FILE:geometry_fixture>
         -DDATA=${LUMIS_DATA_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_outputs -DSCENE=${LUMIS_LIVE_SCENE}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_outputs_cli.cmake)
set_tests_properties(cli.outputs PROPERTIES TIMEOUT ${LUMIS_SLOW_TEST_TIMEOUT})

# Documentation snippets are compiled and run.
add_executable(lights_usage ${PROJECT_SOURCE_DIR}/docs/snippets/lights_usage.cpp)
target_link_libraries(lights_usage PRIVATE lumis::core lumis_warnings)
add_test(NAME docs.lights_usage COMMAND lights_usage ${LUMIS_DATA_DIR}/panoramas/two_lamps_warm_cool.exr)
set_tests_properties(docs.lights_usage PROPERTIES PASS_REGULAR_EXPRESSION "towards \\(-0\\.58")
add_executable(live_usage ${PROJECT_SOURCE_DIR}/docs/snippets/live_usage.cpp)
target_link_libraries(live_usage PRIVATE lumis::core lumis_warnings)
# A still image as a 6-frame stream: the two lamps appear on the 3rd detection (confirm_frames)
# and the unchanged frames after the first are kept, not recomputed.
add_test(NAME docs.live_usage COMMAND live_usage ${LUMIS_DATA_DIR}/panoramas/two_lamps_warm_cool.exr 6)
set_tests_properties(docs.live_usage PROPERTIES PASS_REGULAR_EXPRESSION "frame 2: light 1 towards \\(-0\\.583.*lights: 1 runs, 5 kept")
add_test(NAME cli.environment COMMAND ${CMAKE_COMMAND} -DLUMIS=$<TARGET_FILE:lumis> -DDATA=${LUMIS_DATA_DIR}
         -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_environment -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_environment_cli.cmake)

# The scene layer (OpenSceneGraph, EGL offscreen rendering, glTF).
if(LUMIS_BUILD_SCENE)
  file(GLOB LUMIS_SCENE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scene/*.cpp)
  # Tests that make an OpenGL context (EGL) go in their own binary, labelled `gl`: on a machine
  # without EGL, `ctest -LE gl` runs everything else (tools/test.sh checks that with EGL disabled).
  # A file that renders names one of these.
  set(LUMIS_GL_USERS "OffscreenRenderer|HeadlessGlContext|LiveArScene|renderArScene|ArCompositor")
  set(LUMIS_SCENE_GL_TESTS)
  set(LUMIS_SCENE_PLAIN_TESTS)
  foreach(test_source IN LISTS LUMIS_SCENE_TESTS)
    file(READ ${test_source} test_text)
    if(test_text MATCHES "${LUMIS_GL_USERS}")
      list(APPEND LUMIS_SCENE_GL_TESTS ${test_source})
    else()
      list(APPEND LUMIS_SCENE_PLAIN_TESTS ${test_source})
    endif()
  endforeach()
  foreach(kind IN ITEMS PLAIN GL)
    if(NOT LUMIS_SCENE_${kind}_TESTS)
      continue()
    endif()
    if(kind STREQUAL "GL")
      set(binary lumis_scene_gl_tests)
    else()
      set(binary lumis_scene_tests)
    endif()
    add_executable(${binary} ${LUMIS_SCENE_${kind}_TESTS})
    target_link_libraries(${binary} PRIVATE lumis::scene lumis_test_support GTest::gtest_main
                          opencv_imgcodecs opencv_imgproc lumis_warnings)
    target_compile_definitions(${binary} PRIVATE LUMIS_DATA_DIR="${LUMIS_DATA_DIR}"
                               LUMIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                               LUMIS_OSG_PLUGIN_DIR="${PROJECT_BINARY_DIR}/osgPlugins")
    if(kind STREQUAL "GL")
      gtest_discover_tests(${binary} DISCOVERY_TIMEOUT 120 PROPERTIES LABELS gl)
    else()
      gtest_discover_tests(${binary} DISCOVERY_TIMEOUT 120)
    endif()
  endforeach()
endif()
# The Lua runtime and its sandbox (tests/lua/: hostile scripts, callbacks, properties, reload).
if(LUMIS_BUILD_SCENE)
  file(GLOB LUMIS_LUA_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lua/*.cpp)
  add_executable(lumis_lua_tests ${LUMIS_LUA_TESTS})
  target_link_libraries(lumis_lua_tests PRIVATE lumis::lua lumis_test_support GTest::gtest_main lumis_warnings)
  gtest_discover_tests(lumis_lua_tests DISCOVERY_TIMEOUT 60)
  # `lumis run` as a user runs it; RENDER=ON checks --render-out too (a GL context: label gl).
  add_test(NAME cli.run COMMAND ${CMAKE_COMMAND} -DLUMIS=$<TARGET_FILE:lumis> -DSOURCE=${PROJECT_SOURCE_DIR}
           -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_run -DRENDER=ON -P ${CMAKE_CURRENT_SOURCE_DIR}/lua/scripts/check_run_cli.cmake)
  set_tests_properties(cli.run PROPERTIES TIMEOUT ${LUMIS_SLOW_TEST_TIMEOUT} LABELS gl)
endif()
if(LUMIS_BUILD_SCENE)
  add_test(NAME install.embedding_sample COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${PROJECT_SOURCE_DIR}
           -DOUT=${CMAKE_CURRENT_BINARY_DIR}/embedding -DDATA=${LUMIS_DATA_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_embedding.cmake)
  set_tests_properties(install.embedding_sample PROPERTIES TIMEOUT ${LUMIS_SLOW_TEST_TIMEOUT} LABELS gl)
  # These render (lumis render, lumis live --scene).
  set_tests_properties(cli.live cli.outputs PROPERTIES LABELS gl)
endif()

# The editor's logic without a window (tests/editor/*.cpp); the GUI test under Xvfb is added by
# tests/editor/gui/ when lumis-editor is built.
if(TARGET lumis_editor_core)
  file(GLOB LUMIS_EDITOR_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/editor/*.cpp)
  if(LUMIS_EDITOR_TESTS)
    add_executable(lumis_editor_tests ${LUMIS_EDITOR_TESTS})
    target_link_libraries(lumis_editor_tests PRIVATE lumis_editor_core lumis_test_support GTest::gtest_main lumis_warnings)
    target_compile_definitions(lumis_editor_tests PRIVATE LUMIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    gtest_discover_tests(lumis_editor_tests DISCOVERY_TIMEOUT 60)
  endif()
endif()
if(LUMIS_HAVE_EDITOR_APP AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/editor/gui/CMakeLists.txt)
  add_subdirectory(editor/gui)
endif()

# Every file the documents name exists (docs/*.md, README.md, data/README.shared.md).
find_program(LUMIS_PYTHON3 python3)
if(LUMIS_PYTHON3)
  add_test(NAME api.public_headers COMMAND ${LUMIS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/api/check_public_headers.py ${PROJECT_SOURCE_DIR})
  add_test(NAME docs.links COMMAND ${LUMIS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_doc_links.py ${PROJECT_SOURCE_DIR})
endif()

# docs/scripting.md's examples (BIND), compiled and run.
if(LUMIS_BUILD_SCENE)
  add_executable(scripting_callbacks ${PROJECT_SOURCE_DIR}/docs/snippets/scripting_callbacks.cpp)
  target_link_libraries(scripting_callbacks PRIVATE lumis::lua lumis_warnings)
  add_test(NAME docs.scripting_callbacks COMMAND scripting_callbacks ${CMAKE_CURRENT_BINARY_DIR}/scripting_callbacks_scene)
  set_tests_properties(docs.scripting_callbacks PROPERTIES PASS_REGULAR_EXPRESSION
    "start\tlamp\tspeed\t45.0.*lights\t1\tmain\t1\televation\t60.0.*light on\t1.*pointer\tdown\t320.0\t240.0.*reloaded; turned so far\t3.0.*rotation 7.50 degrees.*destroyed after turning\t7.5.*0 errors; last frame: 1 callbacks")
  add_executable(scripting_embedding ${PROJECT_SOURCE_DIR}/docs/snippets/scripting_embedding.cpp)
  target_link_libraries(scripting_embedding PRIVATE lumis::lua lumis_warnings)
  # samples/scripted_room for 90 frames (3 s): the torus spun 120°, the ball on the floor 0.15 up.
  add_test(NAME docs.scripting_embedding COMMAND scripting_embedding ${PROJECT_SOURCE_DIR}/samples/scripted_room/scene.json
           ${PROJECT_SOURCE_DIR}/materials 90)
  set_tests_properties(docs.scripting_embedding PROPERTIES PASS_REGULAR_EXPRESSION
    "turntable  position \\(0.35, 0.45, 0.20\\) rotation \\(60.0, 0.0, 120.0\\).*ball       position \\(0.65, 0.15, 0.15\\).*0 errors")
endif()
