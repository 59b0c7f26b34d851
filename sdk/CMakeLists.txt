# The SDK layers; each is a target and only depends on the layers below it (see DESIGN.md).
add_subdirectory(core)
option(LUMIS_BUILD_SCENE "Build the OpenSceneGraph scene layer (sdk/scene)" ON)
if(LUMIS_BUILD_SCENE)
  add_subdirectory(scene)
endif()
