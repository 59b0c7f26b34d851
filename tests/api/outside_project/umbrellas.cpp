// Every public header, through the three umbrellas, from the installed tree only; linking
// lumis::lua also proves the package brings Lua 5.4 along.
#include <lumis/core.hpp>
#include <lumis/lua.hpp>
#include <lumis/scene.hpp>

int main()
{
    lumis::LightEstimate estimate;   // core
    lumis::LightRig rig;             // scene
    rig.setEstimate(estimate);
    lumis::LuaRuntime runtime;       // lua
    return estimate.lights.empty() && !runtime.runningInstance() ? 0 : 1;
}
