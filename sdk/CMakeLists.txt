# The SDK layers; each is a target and only depends on the layers below it (see docs/design.md).
add_subdirectory(lumis/core)
option(LUMIS_BUILD_SCENE "Build the OpenSceneGraph scene layer (sdk/lumis/scene)" ON)
if(LUMIS_BUILD_SCENE)
  add_subdirectory(lumis/scene)
  add_subdirectory(lumis/lua)
endif()
