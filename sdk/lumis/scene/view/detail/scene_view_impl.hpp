#pragma once
// The scene view's state, shared by its two halves: scene_view.cpp (the graph and its
// incremental updates) and scene_view_derived.cpp (what is computed from the whole document on
// demand: the pipeline's demand, local probes, virtual lights).
#include <lumis/scene/materials/detail/material_textures.hpp>
#include <lumis/scene/nodes/local_probe.hpp>
#include <lumis/scene/view/detail/view_assets.hpp>
#include <lumis/scene/view/scene_view.hpp>

#include <optional>
#include <unordered_map>

namespace lumis {

struct SceneView::Impl {
    struct ViewNode {
        osg::ref_ptr<osg::MatrixTransform> transform;
        std::string model_path;  // resolved; empty: no model (or it failed to load)
        osg::ref_ptr<osg::Node> model;
        osg::BoundingBox model_box; // the model's box in the node's frame (computed when it is set)
        std::optional<MaterialComponent> material; // as the StateSet has it
        std::unique_ptr<LocalProbe> probe;         // when its material reads a local sample
    };

    Impl(const SceneDocument& document, SceneDocument* followed) : doc(document), follow(followed) {}

    const SceneDocument& doc;
    SceneDocument* follow; // null for a snapshot
    int subscription = 0;
    osg::ref_ptr<osg::Group> virtual_root;
    osg::ref_ptr<osg::Geode> floor;
    SceneSettings settings; // as the floor has them
    std::string library_folder; // the programs were built from this folder's definitions
    view_detail::ModelCache models;
    view_detail::ProgramCache programs;
    material_detail::SlotTextureCache slot_textures; // texture slots' images, by file
    int textures_loaded = 0;                         // image files read for texture slots
    std::unordered_map<NodeId, ViewNode> nodes;
    SceneViewStats stats;
    std::vector<std::string> problems;
    bool strict = true; // while building: errors throw (the constructor's contract)

    // ---- scene_view.cpp
    void build();
    void onChange(const Change& change);
    void problem(const std::string& what);
    const MaterialDefinition* definition(const std::string& name, const std::string& who);
    void addNode(const Node& node);
    void removeNode(NodeId id);
    void reparent(const Node& node);
    void setModel(const Node& node, ViewNode& view);
    void setMaterial(const Node& node, ViewNode& view);
    void setParameter(const Node& node, ViewNode& view, const std::string& key);
    void rebuildState(const Node& node, ViewNode& view);
    void applyTextures(const Node& node, const MaterialDefinition& material, osg::StateSet& state);
    void applySettings(bool force);
    void rebuildRootState();
    osg::Group* groupOf(NodeId parent) const;
    unsigned insertIndex(const Node& node) const;

    // ---- scene_view_derived.cpp (lazy: recomputed when `dirty` on the next read)
    void refresh();
    bool dirty = true;
    PipelineDemand demand;
    std::vector<Light> lights;
    unsigned long long lights_version = 0;
};

} // namespace lumis
