# lumis::core — images, the sphere, light estimation, environment (IBL), polarization, geometry,
# capture, tracking, the frame pipeline and safe file I/O. GLM, OpenCV (with aruco), OpenMesh and
# libv4l2 only: no OpenGL, no OSG.
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d aruco)
find_package(glm REQUIRED)
find_package(OpenMesh REQUIRED) # no version file is shipped (NOTES-deps.md)
find_package(PkgConfig REQUIRED)
pkg_check_modules(V4L2 REQUIRED IMPORTED_TARGET libv4l2)

# The newer capabilities: one folder each, every source in it belongs to the library.
file(GLOB LUMIS_CORE_LIVE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/capture/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/tracking/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/polarization/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/geometry/*.cpp)

add_library(lumis_core
  environment/cube_map.cpp
  environment/cube_map_builder.cpp
  environment/cube_map_updater.cpp
  environment/spherical_harmonics.cpp
  environment/specular_prefilter.cpp
  environment/local_sample.cpp
  composite/differential_composite.cpp
  image/panorama.cpp
  image/image_io.cpp
  image/image_header.cpp
  sphere/equirect_grid.cpp
  sphere/spherical_cap.cpp
  lights/detect_incident_lights.cpp
  image/working_image.cpp
  lights/background_statistics.cpp
  lights/candidate_regions.cpp
  lights/aperture_photometry.cpp
  lights/sphere_detector.cpp
  lights/thesis_detector.cpp
  lights/light_properties.cpp
  lights/light_estimate.cpp
  ${LUMIS_CORE_LIVE_SOURCES}
)
add_library(lumis::core ALIAS lumis_core)
target_include_directories(lumis_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/sdk> $<INSTALL_INTERFACE:include/lumis>)
set_target_properties(lumis_core PROPERTIES EXPORT_NAME core)
target_link_libraries(lumis_core
  PUBLIC glm::glm opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs opencv_videoio opencv_calib3d opencv_aruco PkgConfig::V4L2 OpenMeshCore OpenMeshTools
          $<BUILD_INTERFACE:lumis_warnings>)
target_compile_features(lumis_core PUBLIC cxx_std_20)
