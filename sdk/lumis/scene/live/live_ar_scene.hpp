#pragma once
// An AR scene kept alive across frames (docs/live.md): the graph of a scene document (SceneView,
// updated from the document's commands), the light rig, the environment and local probes, the
// shadows and the differential compositor. It declares what its materials read (the frame
// pipeline's demand, which follows the document), takes each frame's outputs into its live
// nodes — light rig, environment probe, local probes, camera — and renders the composite
// offscreen.
#include <lumis/core/pipeline/frame_pipeline.hpp>
#include <lumis/scene/ar/ar_scene.hpp>
#include <lumis/scene/composite/ar_compositor.hpp>
#include <lumis/scene/document/scene_document.hpp>

#include <memory>
#include <optional>

namespace osg {
class Group;
}

namespace lumis {

class SceneView;
class ShadowMaps;

// The material the real surfaces composite with (its COMPOSITE variant).
inline constexpr const char* kCatcherMaterial = "shadow_catcher";

class LiveArScene {
public:
    // Builds the graph of `document` and follows it: every command applied to the document
    // changes the graph, the demand and the virtual lights from the next frame on. Renders at
    // width × height (0 = the document camera's size). The document must outlive the scene and
    // stay where it is. Throws lumis::Error naming the node for a model or material that cannot
    // be loaded, and when no offscreen GL context can be made.
    explicit LiveArScene(SceneDocument& document, int width = 0, int height = 0);
    // An AR scene as loadArScene reads it: drawn through a document of its own (sceneDocumentOf).
    explicit LiveArScene(const ArScene& scene, int width = 0, int height = 0);
    // The scene of `document` as it is now, never updated from it (renderArScene: one frame).
    static std::unique_ptr<LiveArScene> still(const SceneDocument& document, int width = 0, int height = 0);
    ~LiveArScene();
    LiveArScene(const LiveArScene&) = delete;
    LiveArScene& operator=(const LiveArScene&) = delete;

    // What the materials in use read (materialInputs of every drawn model's variant, and the
    // catcher's). With `tracked_camera` the AR frame and its pose are needed too. Ask again each
    // frame: it follows the document (a material that reads the environment adds the cube map).
    PipelineDemand demand(bool tracked_camera) const;

    // One frame of pipeline outputs into the nodes (only what was updated is uploaded).
    void apply(const FrameOutputs& outputs);
    // The same parts one by one (a still estimate, tests).
    // The rig draws the estimate's lights and the document's virtual lights (when the materials
    // read direct lights) and its ambient_sh; tracked lights keep their slots by id (LightRig).
    void setLights(const LightEstimate& estimate);
    void setEnvironment(const CubeMap& cube, const PrefilteredCubeMap* prefiltered);
    // `object_id`: the node id of a model whose material reads a local sample (demand()).
    void setLocalSample(int object_id, const LocalSample* sample);
    void setCamera(const PinholeCamera& camera);

    // How much a picture may cost. Interactive is for pictures that are replaced within a
    // fraction of a second (an editor's drag): each shadow map has kInteractiveShadowMapSize² texels
    // instead of the scene's (the shadows are blockier); everything else is drawn as in Full.
    enum class RenderQuality { Full, Interactive };
    static constexpr int kInteractiveShadowMapSize = 512;

    // Renders over `camera_frame` (CV_32FC3 linear, or CV_8UC3 sRGB; resized to the render
    // size when it differs), in one pass (ArCompositor): the frame, the real floor multiplying it
    // by the objects' shadow factor, the objects.
    ArFrame render(const cv::Mat& camera_frame, RenderQuality quality = RenderQuality::Full);
    // The modelled real scene (the floor drawn with its lambert material) and the virtual objects,
    // CV_32FC3 linear: a view with no camera frame to composite over (an editor's free camera).
    cv::Mat renderModel(RenderQuality quality = RenderQuality::Full);

    // How the floor's shadow factor is formed (lumis/core/composite/shadow_ratio.hpp): the ratio
    // of occluded to unoccluded irradiance, or differential through the catcher's albedo and the
    // camera's radiance. The document's settings.catcher.composite sets it (and again whenever
    // the settings change).
    void setCompositeForm(CompositeForm form);
    CompositeForm compositeForm() const;

    int width() const;
    const RenderTiming& lastRenderTiming() const; // of the last pass
    int height() const;
    const PinholeCamera& camera() const;
    osg::Group* root(); // the light rig: everything drawn (for a viewer window)
    const SceneDocument& document() const;
    const SceneView& view() const; // the document's graph, its counters and problems
    const ShadowMaps& shadows() const; // the shadow maps: which lights cast, rendered and reused

private:
    struct Still {};
    LiveArScene(const SceneDocument& document, int width, int height, Still);
    void init(const SceneDocument& document, SceneDocument* follow, int width, int height);
    void feedRig();
    void prepareRender(RenderQuality quality); // the rig fed, the quality's shadow technique in place
    std::optional<ScreenRect> receiverRegion();
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace lumis
