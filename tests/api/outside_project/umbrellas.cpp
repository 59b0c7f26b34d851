// Every public header, through the two umbrellas, from the installed tree only.
#include <lumis/core.hpp>
#include <lumis/scene.hpp>

int main()
{
    lumis::LightEstimate estimate;   // core
    lumis::LightRig rig;             // scene
    rig.setEstimate(estimate);
    return estimate.lights.empty() ? 0 : 1;
}
