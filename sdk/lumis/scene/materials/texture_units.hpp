#pragma once
// Replaced by <lumis/scene/materials/shader_interface.hpp>, which holds the texture units with the
// rest of the shader interface. Kept only until the last includers (two tests) move; then removed.
#include <lumis/scene/materials/shader_interface.hpp>
