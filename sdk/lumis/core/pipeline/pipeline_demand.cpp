#include <lumis/core/pipeline/pipeline_demand.hpp>

#include <algorithm>

namespace lumis {

PipelineDemand& PipelineDemand::operator|=(const PipelineDemand& other)
{
    lights = lights || other.lights;
    ambient_sh = ambient_sh || other.ambient_sh;
    environment = environment || other.environment;
    glossy_environment = glossy_environment || other.glossy_environment;
    ar_frame = ar_frame || other.ar_frame;
    camera_pose = camera_pose || other.camera_pose;
    for (const LocalSampleRequest& request : other.local_samples) {
        auto it = std::find_if(local_samples.begin(), local_samples.end(),
                               [&](const LocalSampleRequest& r) { return r.object_id == request.object_id; });
        if (it != local_samples.end())
            *it = request;
        else
            local_samples.push_back(request);
    }
    return *this;
}

bool PipelineDemand::any() const
{
    return lights || ambient_sh || environment || glossy_environment || ar_frame || camera_pose || !local_samples.empty();
}

} // namespace lumis
