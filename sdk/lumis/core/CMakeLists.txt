# lumis::core — images, the sphere, light estimation, environment (IBL), polarization, geometry,
# capture, tracking, the frame pipeline and safe file I/O. GLM, OpenCV (with aruco), OpenMesh and
# libv4l2 only: no OpenGL, no OSG.
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d aruco)
find_package(glm REQUIRED)
find_package(OpenMesh REQUIRED) # no version file is shipped (NOTES-deps.md)
find_package(PkgConfig REQUIRED)
pkg_check_modules(V4L2 REQUIRED IMPORTED_TARGET libv4l2)

# One folder per capability; every source in it (and in its detail/) belongs to the library.
set(LUMIS_CORE_CAPABILITIES io image sphere spatial lights environment composite polarization geometry capture
    tracking pipeline)
set(LUMIS_CORE_SOURCES)
foreach(capability IN LISTS LUMIS_CORE_CAPABILITIES)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${capability}/*.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/${capability}/detail/*.cpp)
  list(APPEND LUMIS_CORE_SOURCES ${sources})
endforeach()

add_library(lumis_core ${LUMIS_CORE_SOURCES})
add_library(lumis::core ALIAS lumis_core)
target_include_directories(lumis_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/sdk> $<INSTALL_INTERFACE:include>)
set_target_properties(lumis_core PROPERTIES EXPORT_NAME core)
target_link_libraries(lumis_core
  PUBLIC glm::glm opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs opencv_videoio opencv_calib3d opencv_aruco PkgConfig::V4L2 OpenMeshCore OpenMeshTools
          $<BUILD_INTERFACE:lumis_warnings>)
target_compile_features(lumis_core PUBLIC cxx_std_20)
