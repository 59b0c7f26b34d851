# The SDK layers; each is a target and only depends on the layers below it (see DESIGN.md).
add_subdirectory(core)
