# editor.gui: lumis-editor under Xvfb plays an input script on a copy of the test room (select
# the sphere, drag the roughness slider, undo, move it with the gizmo, attach a script, save),
# then the saved scene and the viewport / preview screenshots are checked (run_gui_test.cmake).
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgcodecs)
add_executable(editor_gui_image_diff image_diff.cpp)
target_link_libraries(editor_gui_image_diff PRIVATE opencv_core opencv_imgcodecs lumis_warnings)
add_test(NAME editor.gui
         COMMAND ${CMAKE_COMMAND}
                 -DEDITOR=$<TARGET_FILE:lumis-editor>
                 -DIMAGE_DIFF=$<TARGET_FILE:editor_gui_image_diff>
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/editor_gui
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_gui_test.cmake)
set_tests_properties(editor.gui PROPERTIES LABELS gl TIMEOUT 600 SKIP_REGULAR_EXPRESSION "editor.gui SKIPPED")
