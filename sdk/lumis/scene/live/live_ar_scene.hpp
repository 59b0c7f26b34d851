#pragma once
// An AR scene kept alive across frames (docs/live.md): built once from a scene file, it
// declares what its materials read (the frame pipeline's demand), takes each frame's outputs
// into its live nodes — light rig, environment probe, local probes, camera — and renders the
// differential composite offscreen.
#include <lumis/core/pipeline/frame_pipeline.hpp>
#include <lumis/scene/ar/ar_scene.hpp>
#include <lumis/scene/composite/ar_compositor.hpp>

#include <memory>

namespace osg {
class Group;
}

namespace lumis {

class LiveArScene {
public:
    // Loads the materials and models and builds the graph; renders at width × height (0 = the
    // scene camera's size). Throws lumis::Error naming the scene file for bad content, and when
    // no offscreen GL context can be made.
    explicit LiveArScene(const ArScene& scene, int width = 0, int height = 0);
    ~LiveArScene();
    LiveArScene(const LiveArScene&) = delete;
    LiveArScene& operator=(const LiveArScene&) = delete;

    // What the materials in use read (materialInputs of every object's variant, and the
    // catcher's). With `tracked_camera` the AR frame and its pose are needed too.
    PipelineDemand demand(bool tracked_camera) const;

    // One frame of pipeline outputs into the nodes (only what was updated is uploaded).
    void apply(const FrameOutputs& outputs);
    // The same parts one by one (a still estimate, tests).
    // The rig draws the estimate's lights (when the materials read direct lights) and its
    // ambient_sh; tracked lights keep their slots by id (LightRig).
    void setLights(const LightEstimate& estimate);
    void setEnvironment(const CubeMap& cube, const PrefilteredCubeMap* prefiltered);
    void setLocalSample(int object_id, const LocalSample* sample);
    void setCamera(const PinholeCamera& camera);

    // Renders over `camera_frame` (CV_32FC3 linear, or CV_8UC3 sRGB; resized to the render
    // size when it differs).
    ArFrame render(const cv::Mat& camera_frame);

    int width() const;
    const RenderTiming& lastRenderTiming() const; // of the last pass
    int height() const;
    const PinholeCamera& camera() const;
    osg::Group* root(); // the light rig: everything drawn (for a viewer window)

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace lumis
