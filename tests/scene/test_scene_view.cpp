// The scene view: the OSG graph of a scene document, built once and then updated from the
// document's change signal touching only what a change names. Each test counts what the view
// did (SceneViewStats) and checks the graph itself: a parameter edit writes one uniform and
// builds nothing, a move one matrix, a variant one program, an added or removed subtree only that
// subtree; undo gives back the graph it had. No GL context: the view builds OSG state only.
#include <lumis/core/error.hpp>
#include <lumis/scene/document/commands.hpp>
#include <lumis/scene/document/document_file.hpp>
#include <lumis/scene/materials/shader_interface.hpp>
#include <lumis/scene/view/scene_view.hpp>
#include "support/temp_dir.hpp"

#include <gtest/gtest.h>
#include <osg/Program>
#include <osg/Uniform>

#include <filesystem>
#include <sstream>
#include <string>

namespace {

const std::string kMaterials = std::string(LUMIS_SOURCE_DIR) + "/materials";
const std::string kSphere = std::string(LUMIS_DATA_DIR) + "/models/sphere.glb";
const std::string kTorus = std::string(LUMIS_DATA_DIR) + "/models/torus.glb";

lumis::Node modelNode(const std::string& name, const std::string& model, const std::string& material = "lambert",
                      glm::dvec3 position = glm::dvec3(0.0))
{
    lumis::Node n;
    n.name = name;
    n.transform.position = position;
    n.model = lumis::ModelComponent{model};
    n.material = lumis::MaterialComponent{material, {}, {}, {}};
    return n;
}

// A document built by commands: two lambert spheres (one model file), a blinn_phong torus, and
// a group with a child sphere under it (the group has no model nor material).
struct Scene {
    Scene() : document(lumis::loadMaterialLibrary(kMaterials), kMaterials), stack(document)
    {
        document.setAssetsOutsideFolderAllowed(true); // the models are in data/, named absolutely
        lumis::SceneSettings settings;
        settings.camera.width = 64;
        settings.camera.height = 36;
        settings.camera.fx = settings.camera.fy = 50;
        settings.camera.cx = 32;
        settings.camera.cy = 18;
        run<lumis::SetSettings>(settings);
        a = add(modelNode("a", kSphere, "lambert", {0.3, 0.0, 0.0}));
        b = add(modelNode("b", kSphere, "lambert", {-0.3, 0.0, 0.0}));
        torus = add(modelNode("torus", kTorus, "blinn_phong", {0.0, 0.5, 0.0}));
        lumis::Node g;
        g.name = "group";
        g.transform.position = {0.0, 0.0, 0.2};
        group = add(g);
        child = add(modelNode("child", kSphere, "lambert", {0.0, 0.0, 0.1}), group);
    }

    template <typename C, typename... Args>
    void run(Args&&... args)
    {
        stack.execute(std::make_unique<C>(std::forward<Args>(args)...));
    }
    lumis::NodeId add(lumis::Node n, lumis::NodeId parent = lumis::kNoNode)
    {
        auto command = std::make_unique<lumis::AddNode>(std::move(n), parent);
        lumis::AddNode* added = command.get();
        stack.execute(std::move(command));
        return added->id();
    }

    lumis::SceneDocument document;
    lumis::CommandStack stack;
    lumis::NodeId a = 0, b = 0, torus = 0, group = 0, child = 0;
};

std::string uniformText(const osg::Uniform& u)
{
    std::ostringstream out;
    out << u.getName() << "=";
    float f = 0;
    int i = 0;
    bool b = false;
    osg::Vec3 v;
    if (u.getType() == osg::Uniform::FLOAT && u.get(f))
        out << f;
    else if ((u.getType() == osg::Uniform::INT || u.getType() == osg::Uniform::SAMPLER_2D) && u.get(i))
        out << i;
    else if (u.getType() == osg::Uniform::BOOL && u.get(b))
        out << b;
    else if (u.getType() == osg::Uniform::FLOAT_VEC3 && u.get(v))
        out << v.x() << "," << v.y() << "," << v.z();
    else
        out << "(type " << u.getType() << ")";
    return out.str();
}

// Everything the view drew of a subtree, as text: names, matrices, masks, programs, uniforms,
// the models' nodes, the floor's box and the order of the children.
void describe(const osg::Node& node, std::ostringstream& out, int depth)
{
    out << std::string(static_cast<std::size_t>(2 * depth), ' ') << node.className() << " '" << node.getName() << "' mask "
        << node.getNodeMask();
    if (const auto* t = dynamic_cast<const osg::MatrixTransform*>(&node)) {
        out << " matrix";
        for (int k = 0; k < 16; ++k)
            out << " " << t->getMatrix().ptr()[k];
    }
    if (const osg::StateSet* state = node.getStateSet()) {
        if (const auto* p = dynamic_cast<const osg::Program*>(state->getAttribute(osg::StateAttribute::PROGRAM)))
            out << " program " << p->getName();
        for (const auto& [name, entry] : state->getUniformList())
            out << " " << uniformText(*entry.first);
    }
    if (const auto* geode = dynamic_cast<const osg::Geode*>(&node)) {
        const osg::BoundingBox box = geode->getBoundingBox();
        out << " box " << box.xMin() << " " << box.yMin() << " " << box.zMin() << " " << box.xMax() << " " << box.yMax() << " "
            << box.zMax();
    }
    out << "\n";
    const auto* group = node.asGroup();
    for (unsigned i = 0; group && i < group->getNumChildren(); ++i)
        describe(*group->getChild(i), out, depth + 1);
}

std::string describe(const lumis::SceneView& view)
{
    std::ostringstream out;
    describe(*view.virtualRoot(), out, 0);
    describe(*view.realRoot(), out, 0);
    return out.str();
}

osg::Vec3 uniformVec3(const osg::StateSet* state, const std::string& parameter)
{
    osg::Vec3 v(-1, -1, -1);
    const osg::Uniform* u = state ? state->getUniform(lumis::kParameterUniformPrefix + parameter) : nullptr;
    if (u)
        u->get(v);
    return v;
}

const osg::Program* programOf(const osg::Node* node)
{
    const osg::StateSet* state = node ? node->getStateSet() : nullptr;
    return state ? dynamic_cast<const osg::Program*>(state->getAttribute(osg::StateAttribute::PROGRAM)) : nullptr;
}

TEST(SceneView, BuildsEachNodeOnceAndSharesModelsAndPrograms)
{
    Scene scene;
    const lumis::SceneView view(scene.document);
    const lumis::SceneViewStats& s = view.stats();
    EXPECT_EQ(s.nodes_built, 5);
    EXPECT_EQ(s.models_loaded, 2);  // sphere.glb (three nodes) and torus.glb
    EXPECT_EQ(s.programs_built, 2); // lambert+SHADOWS (the spheres, the floor, the default) and blinn_phong+SHADOWS
    EXPECT_EQ(s.matrices_set, 5);
    EXPECT_EQ(s.floors_built, 1);
    EXPECT_EQ(view.modelOf(scene.a), view.modelOf(scene.b));
    EXPECT_EQ(view.modelOf(scene.a), view.modelOf(scene.child));
    EXPECT_EQ(programOf(view.transformOf(scene.a)), programOf(view.transformOf(scene.b)));
    EXPECT_NE(programOf(view.transformOf(scene.a)), programOf(view.transformOf(scene.torus)));
    // The hierarchy: the child's transform is under the group's, the roots under the view's root.
    ASSERT_NE(view.transformOf(scene.child), nullptr);
    EXPECT_EQ(view.transformOf(scene.child)->getParent(0), view.transformOf(scene.group));
    EXPECT_EQ(view.transformOf(scene.group)->getParent(0), view.virtualRoot());
    EXPECT_EQ(view.virtualRoot()->getNumChildren(), 4u);
    EXPECT_EQ(view.modelOf(scene.group), nullptr);
    EXPECT_EQ(view.transformOf(scene.group)->getStateSet(), nullptr); // it draws with what is above it
    EXPECT_EQ(view.transformOf(12345), nullptr);
    EXPECT_TRUE(view.problems().empty());
}

TEST(SceneView, AParameterEditWritesOneUniformAndBuildsNothing)
{
    Scene scene;
    lumis::SceneView view(scene.document);
    const osg::Program* program = programOf(view.transformOf(scene.a));
    const std::string before_b = describe(view);
    view.resetStats();
    scene.run<lumis::SetParameter>(scene.a, "albedo", std::vector<double>{0.9, 0.1, 0.2});
    lumis::SceneViewStats expected;
    expected.uniforms_set = 1;
    EXPECT_EQ(view.stats(), expected);
    const osg::Vec3 albedo = uniformVec3(view.transformOf(scene.a)->getStateSet(), "albedo");
    EXPECT_FLOAT_EQ(albedo.x(), 0.9f);
    EXPECT_FLOAT_EQ(albedo.y(), 0.1f);
    EXPECT_FLOAT_EQ(albedo.z(), 0.2f);
    EXPECT_EQ(programOf(view.transformOf(scene.a)), program);
    // Node b shares a's model and program, not its uniforms.
    EXPECT_FLOAT_EQ(uniformVec3(view.transformOf(scene.b)->getStateSet(), "albedo").x(), 0.8f); // lambert's default
    // A drag of 50 steps in one gesture: 50 uniform writes, still nothing built.
    view.resetStats();
    scene.stack.beginGesture();
    for (int i = 0; i < 50; ++i)
        scene.run<lumis::SetParameter>(scene.a, "albedo", std::vector<double>{0.01 * i, 0.5, 0.5});
    scene.stack.endGesture();
    expected.uniforms_set = 50;
    EXPECT_EQ(view.stats(), expected);
    // Undo: the default again (the parameter unset), one uniform.
    view.resetStats();
    scene.stack.undo();
    scene.stack.undo();
    expected.uniforms_set = 2;
    EXPECT_EQ(view.stats(), expected);
    EXPECT_EQ(describe(view), before_b);
}

TEST(SceneView, AMoveSetsOneMatrix)
{
    Scene scene;
    lumis::SceneView view(scene.document);
    view.resetStats();
    lumis::Transform t;
    t.position = {1.0, 2.0, 3.0};
    t.rotation_deg = {0.0, 0.0, 90.0};
    t.scale = {2.0, 2.0, 2.0};
    scene.run<lumis::SetTransform>(scene.group, t);
    lumis::SceneViewStats expected;
    expected.matrices_set = 1;
    EXPECT_EQ(view.stats(), expected);
    const osg::Matrixd m = view.transformOf(scene.group)->getMatrix();
    // The group's +X goes to +Y (90° about Z), scaled by 2, then moved to (1, 2, 3).
    const osg::Vec3d x = osg::Vec3d(1, 0, 0) * m;
    EXPECT_NEAR(x.x(), 1.0, 1e-12);
    EXPECT_NEAR(x.y(), 4.0, 1e-12);
    EXPECT_NEAR(x.z(), 3.0, 1e-12);
    // The child moves with its parent (the graph's hierarchy): its world position follows.
    const osg::Matrixd world = view.transformOf(scene.child)->getWorldMatrices(view.virtualRoot())[0];
    const osg::Vec3d child_origin = osg::Vec3d(0, 0, 0) * world;
    EXPECT_NEAR(child_origin.z(), 3.0 + 2.0 * 0.1, 1e-12);
}

TEST(SceneView, AVariantSwitchBuildsOneProgramAndKeepsTheUniforms)
{
    Scene scene;
    lumis::SceneView view(scene.document);
    const osg::StateSet* state = view.transformOf(scene.a)->getStateSet();
    const osg::Uniform* albedo = state->getUniform(lumis::kParameterUniformPrefix + std::string("albedo"));
    const osg::Program* before = programOf(view.transformOf(scene.a));
    view.resetStats();
    scene.run<lumis::SetVariant>(scene.a, std::vector<std::string>{"IBL_FRESNEL"});
    lumis::SceneViewStats expected;
    expected.programs_built = 1;
    EXPECT_EQ(view.stats(), expected);
    const osg::Program* after = programOf(view.transformOf(scene.a));
    ASSERT_NE(after, nullptr);
    EXPECT_NE(after, before);
    EXPECT_NE(after->getName().find("IBL_FRESNEL"), std::string::npos) << after->getName();
    EXPECT_EQ(view.transformOf(scene.a)->getStateSet(), state); // the same StateSet and uniforms
    EXPECT_EQ(state->getUniform(lumis::kParameterUniformPrefix + std::string("albedo")), albedo);
    EXPECT_EQ(programOf(view.transformOf(scene.b)), before); // b keeps its own
    // The same variant on b: the program exists, nothing is built.
    view.resetStats();
    scene.run<lumis::SetVariant>(scene.b, std::vector<std::string>{"IBL_FRESNEL"});
    EXPECT_EQ(view.stats(), lumis::SceneViewStats{});
    EXPECT_EQ(programOf(view.transformOf(scene.b)), after);
    // Another material rebuilds that node's state: one program, its schema's uniforms.
    view.resetStats();
    scene.run<lumis::SetMaterial>(scene.b, lumis::MaterialComponent{"fresnel", {}, {}, {}});
    EXPECT_EQ(view.stats().programs_built, 1);
    EXPECT_EQ(view.stats().nodes_built, 0);
    EXPECT_EQ(view.stats().models_loaded, 0);
    EXPECT_NE(programOf(view.transformOf(scene.b))->getName().find("fresnel"), std::string::npos);
}

TEST(SceneView, AddedRemovedAndMovedSubtreesTouchOnlyThatSubtree)
{
    Scene scene;
    lumis::SceneView view(scene.document);
    const osg::MatrixTransform* a = view.transformOf(scene.a);
    const osg::MatrixTransform* torus = view.transformOf(scene.torus);
    const std::string before = describe(view);

    // Removing the group removes it and its child: two nodes, nothing built.
    view.resetStats();
    scene.run<lumis::RemoveNode>(scene.group);
    lumis::SceneViewStats expected;
    expected.nodes_removed = 2;
    EXPECT_EQ(view.stats(), expected);
    EXPECT_EQ(view.transformOf(scene.group), nullptr);
    EXPECT_EQ(view.transformOf(scene.child), nullptr);
    EXPECT_EQ(view.virtualRoot()->getNumChildren(), 3u);
    // Undo puts the subtree back: two nodes built, at the same place, the model still shared.
    view.resetStats();
    scene.stack.undo();
    EXPECT_EQ(view.stats().nodes_built, 2);
    EXPECT_EQ(view.stats().models_loaded, 0); // sphere.glb is still held by a and b
    EXPECT_EQ(view.stats().programs_built, 0);
    EXPECT_EQ(describe(view), before);
    EXPECT_EQ(view.transformOf(scene.a), a); // the others untouched
    EXPECT_EQ(view.transformOf(scene.torus), torus);

    // A new node under the torus: one node built (its model file is new: one load).
    view.resetStats();
    const lumis::NodeId ring = scene.add(modelNode("ring", kTorus, "lambert", {0.0, 0.0, 0.3}), scene.torus);
    EXPECT_EQ(view.stats().nodes_built, 1);
    EXPECT_EQ(view.stats().models_loaded, 0); // torus.glb is held by the torus
    EXPECT_EQ(view.transformOf(ring)->getParent(0), torus);
    EXPECT_EQ(torus->getChild(0), view.modelOf(scene.torus)); // the model first, then the children
    EXPECT_EQ(torus->getChild(1), view.transformOf(ring));

    // Reparenting the group under a: one node moved, nothing built or removed.
    view.resetStats();
    scene.run<lumis::Reparent>(scene.group, scene.a, 0);
    expected = {};
    expected.nodes_moved = 1;
    EXPECT_EQ(view.stats(), expected);
    EXPECT_EQ(view.transformOf(scene.group)->getParent(0), a);
    EXPECT_EQ(a->getChild(1), view.transformOf(scene.group));
    EXPECT_EQ(view.transformOf(scene.group)->getNumParents(), 1u);

    // Undo both: the graph it had.
    scene.stack.undo();
    scene.stack.undo();
    EXPECT_EQ(describe(view), before);
}

TEST(SceneView, UndoRestoresMatricesUniformsProgramsAndOrder)
{
    Scene scene;
    lumis::SceneView view(scene.document);
    const std::string before = describe(view);
    lumis::Transform t;
    t.position = {0.1, 0.2, 0.3};
    scene.run<lumis::SetTransform>(scene.a, t);
    scene.run<lumis::SetParameter>(scene.torus, "shininess", std::vector<double>{200.0});
    scene.run<lumis::SetVariant>(scene.b, std::vector<std::string>{"IBL_REFLECTION"});
    scene.run<lumis::SetVisible>(scene.child, false);
    scene.run<lumis::Reparent>(scene.torus, scene.group, 0);
    scene.run<lumis::SetMaterial>(scene.a, lumis::MaterialComponent{"refraction", {}, {}, {}});
    scene.run<lumis::SetModel>(scene.b, lumis::ModelComponent{kTorus});
    scene.run<lumis::Rename>(scene.group, "renamed");
    lumis::SceneSettings settings = scene.document.settings();
    settings.catcher_albedo.rgb = {0.2, 0.3, 0.4};
    settings.catcher_size = 3.0;
    scene.run<lumis::SetSettings>(settings);
    const std::string edited = describe(view);
    EXPECT_NE(edited, before);
    EXPECT_EQ(view.transformOf(scene.child)->getNodeMask(), 0u);
    // A fresh view of the edited document draws the same graph as the edited view.
    EXPECT_EQ(describe(*lumis::SceneView::snapshot(scene.document)), edited);
    while (scene.stack.canUndo())
        scene.stack.undo();
    // Back to the document as it was built: the same graph as a fresh view of it.
    const std::string fresh = describe(*lumis::SceneView::snapshot(scene.document));
    EXPECT_EQ(describe(view), fresh);
    EXPECT_TRUE(view.problems().empty());
}

TEST(SceneView, TheDemandFollowsTheDrawnMaterials)
{
    Scene scene;
    lumis::SceneView view(scene.document);
    lumis::PipelineDemand d = view.demand();
    EXPECT_TRUE(d.lights);
    EXPECT_TRUE(d.ambient_sh);
    EXPECT_FALSE(d.environment);
    EXPECT_FALSE(d.glossy_environment);
    EXPECT_TRUE(d.local_samples.empty());
    // A material that reads the prefiltered environment: the demand has it at once.
    scene.run<lumis::SetMaterial>(scene.b, lumis::MaterialComponent{"fresnel", {}, {}, {}});
    EXPECT_TRUE(view.demand().glossy_environment);
    // Hidden, it is not drawn, so not read.
    scene.run<lumis::SetVisible>(scene.b, false);
    EXPECT_FALSE(view.demand().glossy_environment);
    scene.run<lumis::SetVisible>(scene.b, true);
    // A local sample for a model whose material reads one, with its box in the world: sphere.glb
    // (radius 0.15, resting on its origin) at the group's (0, 0, 0.2) plus the child's (0, 0, 0.1).
    scene.run<lumis::SetVariant>(scene.child, std::vector<std::string>{"IBL_REFLECTION", "IBL_LOCAL"});
    d = view.demand();
    ASSERT_EQ(d.local_samples.size(), 1u);
    EXPECT_EQ(d.local_samples[0].object_id, static_cast<int>(scene.child));
    EXPECT_NEAR(0.5 * (d.local_samples[0].bounds.min.z + d.local_samples[0].bounds.max.z), 0.3 + 0.15, 0.02);
    const osg::StateSet* state = view.transformOf(scene.child)->getStateSet();
    EXPECT_NE(state->getUniform(lumis::kLocalSampleSampler), nullptr);
    // Moving the group moves the box.
    lumis::Transform t;
    t.position = {0.0, 0.0, 1.2};
    scene.run<lumis::SetTransform>(scene.group, t);
    d = view.demand();
    ASSERT_EQ(d.local_samples.size(), 1u);
    EXPECT_NEAR(0.5 * (d.local_samples[0].bounds.min.z + d.local_samples[0].bounds.max.z), 1.3 + 0.15, 0.02);
    // Without IBL_LOCAL no sample and no probe.
    scene.stack.undo();
    scene.stack.undo();
    EXPECT_TRUE(view.demand().local_samples.empty());
    EXPECT_EQ(view.transformOf(scene.child)->getStateSet()->getUniform(lumis::kLocalSampleSampler), nullptr);
}

TEST(SceneView, AModelThatCannotBeLoadedIsAProblemNotAThrow)
{
    Scene scene;
    lumis::SceneView view(scene.document);
    lumis::test::TempDir dir("lumis_view_");
    scene.run<lumis::SetModel>(scene.a, lumis::ModelComponent{dir.file("missing.glb")});
    ASSERT_EQ(view.problems().size(), 1u);
    EXPECT_NE(view.problems()[0].find("node " + std::to_string(scene.a) + " ('a') model"), std::string::npos)
        << view.problems()[0];
    EXPECT_NE(view.problems()[0].find("missing.glb"), std::string::npos) << view.problems()[0];
    EXPECT_EQ(view.modelOf(scene.a), nullptr);
    EXPECT_NE(view.modelOf(scene.b), nullptr); // the others are still drawn
    // Undo: the model again.
    scene.stack.undo();
    EXPECT_NE(view.modelOf(scene.a), nullptr);
    EXPECT_EQ(view.modelOf(scene.a), view.modelOf(scene.b));
    // Building a view of a document whose model is missing does throw, naming the node.
    scene.run<lumis::SetModel>(scene.a, lumis::ModelComponent{dir.file("missing.glb")});
    try {
        lumis::SceneView fresh(scene.document);
        ADD_FAILURE() << "a view of a document with a missing model was built";
    } catch (const lumis::Error& e) {
        EXPECT_NE(std::string(e.what()).find("('a') model"), std::string::npos) << e.what();
    }
}

TEST(SceneView, TheSameModelSetAgainIsReadAgainForEveryNodeUsingIt)
{
    lumis::test::TempDir dir("lumis_view_");
    const std::string copy = dir.file("ball.glb");
    std::filesystem::copy_file(kSphere, copy);
    Scene scene;
    scene.run<lumis::SetModel>(scene.a, lumis::ModelComponent{copy});
    scene.run<lumis::SetModel>(scene.b, lumis::ModelComponent{copy});
    lumis::SceneView view(scene.document);
    const osg::Node* old_model = view.modelOf(scene.a);
    view.resetStats();
    std::filesystem::copy_file(kTorus, copy, std::filesystem::copy_options::overwrite_existing);
    scene.run<lumis::SetModel>(scene.a, lumis::ModelComponent{copy});
    EXPECT_EQ(view.stats().models_loaded, 1);
    EXPECT_NE(view.modelOf(scene.a), old_model);
    EXPECT_EQ(view.modelOf(scene.a), view.modelOf(scene.b));
    EXPECT_EQ(view.transformOf(scene.a)->getChild(0), view.modelOf(scene.a));
}

TEST(SceneView, SettingsChangeTheFloorOnly)
{
    Scene scene;
    lumis::SceneView view(scene.document);
    view.resetStats();
    lumis::SceneSettings settings = scene.document.settings();
    settings.catcher_albedo.rgb = {0.25, 0.5, 0.75};
    scene.run<lumis::SetSettings>(settings);
    lumis::SceneViewStats expected;
    expected.uniforms_set = 1;
    EXPECT_EQ(view.stats(), expected);
    EXPECT_FLOAT_EQ(uniformVec3(view.realRoot()->getStateSet(), "albedo").z(), 0.75f);
    view.resetStats();
    settings.catcher_z = -0.5;
    scene.run<lumis::SetSettings>(settings);
    expected = {};
    expected.floors_built = 1;
    EXPECT_EQ(view.stats(), expected);
    EXPECT_NEAR(view.realRoot()->getBoundingBox().zMin(), -0.5, 1e-6);
    // Settings that do not draw (the estimate's) touch nothing.
    view.resetStats();
    settings.estimate.cube_face_size = 64;
    scene.run<lumis::SetSettings>(settings);
    EXPECT_EQ(view.stats(), lumis::SceneViewStats{});
}

TEST(SceneView, ASampleSceneFileIsDrawnAsItsDocument)
{
    lumis::SceneDocument document =
        lumis::loadSceneDocument(std::string(LUMIS_SOURCE_DIR) + "/samples/ar_room/scene.json", kMaterials);
    lumis::SceneView view(document);
    EXPECT_EQ(view.stats().nodes_built, static_cast<int>(document.nodeCount()));
    const lumis::NodeId sphere = document.roots().at(0);
    const osg::Vec3d origin = osg::Vec3d(0, 0, 0) * view.transformOf(sphere)->getMatrix();
    EXPECT_NEAR(origin.x(), 0.3, 1e-12);
    EXPECT_NEAR(origin.y(), 0.5, 1e-12);
    EXPECT_FLOAT_EQ(uniformVec3(view.transformOf(sphere)->getStateSet(), "albedo").x(), 0.6f);
}

} // namespace
