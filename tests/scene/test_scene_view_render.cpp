// A LiveArScene follows its document: after edits through the command stack (a parameter, a
// move, a new model under another node, a variant, a virtual lamp) it renders what a LiveArScene
// built fresh from the edited document renders; a material that starts reading the environment
// brings the cube map stage on the next pipeline frame; a virtual lamp lights the object and,
// switched off, leaves the frame as it was.
#include <lumis/core/capture/file_sources.hpp>
#include <lumis/core/image/image_io.hpp>
#include <lumis/core/pipeline/frame_pipeline.hpp>
#include <lumis/scene/document/commands.hpp>
#include <lumis/scene/document/document_file.hpp>
#include <lumis/scene/live/live_ar_scene.hpp>
#include <lumis/scene/view/scene_view.hpp>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include <string>

namespace {

const std::string kScene = std::string(LUMIS_SOURCE_DIR) + "/samples/ar_room/scene.json";
const std::string kMaterials = std::string(LUMIS_SOURCE_DIR) + "/materials";
constexpr int kWidth = 240, kHeight = 135;

// The sample's panorama as `lumis live` reads a still image.
lumis::Frame panoramaFrame(const lumis::SceneDocument& document)
{
    return lumis::readImageFrame(document.resolvePath(document.settings().panorama));
}

// The sample's lights, estimated once (raw detections: no filter).
const lumis::LightEstimate& sampleEstimate()
{
    static const lumis::LightEstimate estimate = [] {
        const lumis::SceneDocument document = lumis::loadSceneDocument(kScene, kMaterials);
        const lumis::Frame pano = panoramaFrame(document);
        lumis::FramePipelineOptions options;
        options.filter_lights = false;
        lumis::FramePipeline pipeline(options);
        lumis::PipelineDemand demand;
        demand.lights = demand.ambient_sh = true;
        return pipeline.process(&pano, nullptr, demand).estimate;
    }();
    return estimate;
}

cv::Mat cameraFrame(const lumis::SceneDocument& document)
{
    return lumis::readLinearImage(document.resolvePath(document.settings().frame)).rgb;
}

cv::Mat renderOnce(lumis::LiveArScene& live, const cv::Mat& camera)
{
    live.render(camera); // programs new since the last frame compile, the shadow map settles
    return live.render(camera).composite.clone();
}

struct ArFrameMask {
    cv::Mat composite, mask;
};

double maxDifference(const cv::Mat& a, const cv::Mat& b) { return cv::norm(a, b, cv::NORM_INF); }

// The edits, as a user would make them: each through the command stack.
void edit(lumis::SceneDocument& document, lumis::CommandStack& stack)
{
    const lumis::NodeId sphere = document.roots().at(0);
    stack.execute(std::make_unique<lumis::SetParameter>(sphere, "albedo", std::vector<double>{0.8, 0.3, 0.2}));
    lumis::Transform moved = document.node(sphere)->transform;
    moved.position += glm::dvec3(-0.2, -0.1, 0.0);
    stack.execute(std::make_unique<lumis::SetTransform>(sphere, moved));
    lumis::Node torus;
    torus.name = "torus";
    torus.transform.position = {0.0, 0.0, 0.35};
    torus.transform.scale = glm::dvec3(0.1);
    torus.model = lumis::ModelComponent{"data/models/torus.glb"};
    torus.material = lumis::MaterialComponent{"blinn_phong", {}, {{"albedo", {0.2, 0.5, 0.8}}}, {}};
    stack.execute(std::make_unique<lumis::AddNode>(torus, sphere));
    stack.execute(std::make_unique<lumis::SetVariant>(sphere, std::vector<std::string>{"PER_VERTEX_LIGHTING"}));
    lumis::Node lamp;
    lamp.name = "lamp";
    lamp.transform.rotation_deg = {30.0, 0.0, 0.0};
    lamp.light = lumis::VirtualLightComponent{lumis::VirtualLightKind::Directional, lumis::Colour{{1.0, 0.9, 0.7}}, 0.5};
    stack.execute(std::make_unique<lumis::AddNode>(lamp));
}

TEST(LiveArSceneOnADocument, AnEditedSceneRendersLikeAFreshBuildOfTheEditedDocument)
{
    lumis::SceneDocument document = lumis::loadSceneDocument(kScene, kMaterials);
    lumis::CommandStack stack(document);
    const cv::Mat camera = cameraFrame(document);
    lumis::LiveArScene live(document, kWidth, kHeight);
    live.setLights(sampleEstimate());
    const cv::Mat before = renderOnce(live, camera);

    edit(document, stack);
    const cv::Mat edited = renderOnce(live, camera);
    EXPECT_TRUE(live.view().problems().empty());

    lumis::SceneDocument fresh_document = lumis::loadSceneDocument(kScene, kMaterials);
    lumis::CommandStack fresh_stack(fresh_document);
    edit(fresh_document, fresh_stack);
    lumis::LiveArScene fresh(fresh_document, kWidth, kHeight);
    fresh.setLights(sampleEstimate());
    const cv::Mat rebuilt = renderOnce(fresh, camera);

    const double against_fresh = maxDifference(edited, rebuilt);
    const double against_before = maxDifference(edited, before);
    RecordProperty("edited_vs_fresh_max", std::to_string(against_fresh));
    RecordProperty("edited_vs_before_max", std::to_string(against_before));
    EXPECT_LE(against_fresh, 1.0 / 255.0);
    EXPECT_GT(against_before, 0.05); // the edits show

    // Undo everything: the frame of the document as loaded.
    while (stack.canUndo())
        stack.undo();
    EXPECT_LE(maxDifference(renderOnce(live, camera), before), 1.0 / 255.0);
}

TEST(LiveArSceneOnADocument, AMaterialThatReadsTheEnvironmentAddsTheCubeMapOnTheNextFrame)
{
    lumis::SceneDocument document = lumis::loadSceneDocument(kScene, kMaterials);
    lumis::CommandStack stack(document);
    lumis::LiveArScene live(document, kWidth, kHeight);
    const lumis::Frame pano = panoramaFrame(document);
    lumis::FramePipeline pipeline;
    const lumis::FrameOutputs& first = pipeline.process(&pano, nullptr, live.demand(false));
    EXPECT_EQ(first.cube_map, nullptr); // the sample is diffuse: no cube map
    live.apply(first);

    stack.execute(std::make_unique<lumis::SetMaterial>(document.roots().at(0), lumis::MaterialComponent{"fresnel", {}, {}, {}}));
    EXPECT_TRUE(live.demand(false).glossy_environment);
    const lumis::FrameOutputs& next = pipeline.process(&pano, nullptr, live.demand(false));
    ASSERT_NE(next.cube_map, nullptr);
    EXPECT_GT(next.cube_faces_rebuilt, 0);
    EXPECT_NE(next.prefiltered, nullptr);
    live.apply(next);
    EXPECT_NO_THROW(renderOnce(live, cameraFrame(document)));

    // Back to lambert: the demand drops the environment again.
    stack.undo();
    EXPECT_FALSE(live.demand(false).glossy_environment);
    EXPECT_FALSE(live.demand(false).environment);
}

TEST(LiveArSceneOnADocument, AVirtualLampLightsTheObjectAndSwitchedOffLeavesTheFrameAsItWas)
{
    lumis::SceneDocument document = lumis::loadSceneDocument(kScene, kMaterials);
    lumis::CommandStack stack(document);
    const cv::Mat camera = cameraFrame(document);
    lumis::LiveArScene live(document, kWidth, kHeight);
    lumis::LightEstimate ambient_only = sampleEstimate();
    ambient_only.lights.clear(); // the room's lamp off: only the lamp the document adds lights it
    live.setLights(ambient_only);
    const ArFrameMask unlit = [&] {
        live.render(camera);
        const lumis::ArFrame f = live.render(camera);
        return ArFrameMask{f.composite.clone(), f.mask.clone()};
    }();

    lumis::Node lamp;
    lamp.name = "lamp";
    lamp.light = lumis::VirtualLightComponent{lumis::VirtualLightKind::Directional, lumis::Colour{{1.0, 1.0, 1.0}}, 3.0};
    auto add = std::make_unique<lumis::AddNode>(lamp);
    lumis::AddNode* added = add.get();
    stack.execute(std::move(add));
    const cv::Mat lit = renderOnce(live, camera);
    // The sphere (where the mask covers it) is brighter under the lamp straight above it.
    const cv::Mat covered = unlit.mask > 0.99f;
    ASSERT_GT(cv::countNonZero(covered), 50);
    const double unlit_level = cv::mean(unlit.composite, covered)[1];
    const double lit_level = cv::mean(lit, covered)[1];
    RecordProperty("unlit_level", std::to_string(unlit_level));
    RecordProperty("lit_level", std::to_string(lit_level));
    EXPECT_GT(lit_level, unlit_level * 1.5);

    lumis::VirtualLightComponent off = *document.node(added->id())->light;
    off.enabled = false;
    stack.execute(std::make_unique<lumis::SetLight>(added->id(), off));
    EXPECT_LE(maxDifference(renderOnce(live, camera), unlit.composite), 1.0 / 255.0);
}

} // namespace
