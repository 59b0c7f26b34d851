#pragma once
// The OSG graph of a scene document (docs/rendering.md, "The scene view"): built once, then kept
// up to date from the document's change signal, touching only what a change names — a parameter
// edit writes one uniform, a move one matrix, a variant switch one program, an added subtree
// builds that subtree. The graph is a view: nothing in it is the scene's state, and nothing
// changes the document from here.
//
// Per document node, in the document's hierarchy under virtualRoot(): a MatrixTransform (the
// node's transform; its node mask says whether it is visible) holding the node's glTF model
// (loaded once per file and shared by every node that uses it) and then its children's
// transforms in order. The node's StateSet carries its material's program (built once per
// material and variant, shared) and parameter uniforms; a node without a material draws with its
// nearest ancestor's (inherited state), and at the top with the default, lambert. realRoot() is
// the modelled real scene: the catcher floor of the settings.
#include <lumis/core/environment/local_sample.hpp>
#include <lumis/core/lights/light_estimate.hpp>
#include <lumis/core/pipeline/pipeline_demand.hpp>
#include <lumis/scene/document/scene_document.hpp>

#include <osg/Geode>
#include <osg/Group>
#include <osg/MatrixTransform>

#include <memory>
#include <string>
#include <vector>

namespace lumis {

// What the view did since it was built (or since resetStats): the tests' proof that an edit
// touched only what it named.
struct SceneViewStats {
    int nodes_built = 0;    // MatrixTransforms made for document nodes
    int nodes_removed = 0;  // taken out of the graph
    int nodes_moved = 0;    // put under another parent or at another place among siblings
    int programs_built = 0; // buildProgram calls (one per material and variant in use)
    int models_loaded = 0;  // glTF files read (one per file, shared by the nodes that use it)
    int uniforms_set = 0;   // material parameter uniforms written
    int matrices_set = 0;   // node matrices written
    int masks_set = 0;      // node masks written (visibility)
    int floors_built = 0;   // catcher floor geometry made
    bool operator==(const SceneViewStats&) const = default;
};

class SceneView {
public:
    // Builds the graph of `document` and follows its changes until destroyed. The document must
    // outlive the view and stay where it is (the view keeps a reference and a subscription).
    // Throws lumis::Error naming the node for a model that cannot be loaded or a material whose
    // shaders cannot be assembled; later changes never throw (see problems()).
    explicit SceneView(SceneDocument& document);
    // The graph of `document` as it is now, never updated (a still frame).
    static std::unique_ptr<SceneView> snapshot(const SceneDocument& document);
    ~SceneView();
    SceneView(const SceneView&) = delete;
    SceneView& operator=(const SceneView&) = delete;

    osg::Group* virtualRoot() const; // the document's nodes (under the light rig, see LiveArScene)
    osg::Geode* realRoot() const;    // the catcher floor (kReceivesShadowMask)
    // The transform of a node, nullptr when the document has no such node.
    osg::MatrixTransform* transformOf(NodeId id) const;
    // The model under a node's transform (shared), nullptr when it has none.
    osg::Node* modelOf(NodeId id) const;

    // What the materials of the drawn models (visible, with a model) and the floor read: lights,
    // ambient SH, environment, glossy environment, and a local sample per model whose material
    // reads one (object_id = the node id, its box in world space). No pose, no AR frame.
    const PipelineDemand& demand() const;
    // The document's enabled virtual lights of visible nodes as rig lights (virtual_lights.hpp),
    // strongest first, seen from the centre of the drawn models' box.
    const std::vector<Light>& virtualLights() const;
    // Changes whenever virtualLights() may have changed (a light, a move, a model, visibility).
    unsigned long long lightsVersion() const;
    // A local sample for the model of `node` (LocalProbe on its StateSet); nullptr keeps the last.
    void setLocalSample(NodeId node, const LocalSample* sample);

    const SceneViewStats& stats() const;
    void resetStats();
    // What a change could not do (a model file that cannot be read, a shader that cannot be
    // assembled): the node is drawn without it, the rest goes on. The last kMaxProblems are kept.
    static constexpr std::size_t kMaxProblems = 64;
    const std::vector<std::string>& problems() const;
    void clearProblems();

private:
    struct Impl;
    explicit SceneView(const SceneDocument& document, SceneDocument* follow);
    std::unique_ptr<Impl> impl_;
};

} // namespace lumis
