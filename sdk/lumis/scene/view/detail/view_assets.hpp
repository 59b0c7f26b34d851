#pragma once
// What the scene view shares between nodes: glTF models (one per file) and material programs
// (one per material and variant), and the one-uniform write of a parameter edit.
#include <lumis/scene/document/scene_document.hpp>
#include <lumis/scene/materials/material_definition.hpp>

#include <osg/Matrixd>
#include <osg/Node>
#include <osg/Program>
#include <osg/StateSet>
#include <osg/ref_ptr>

#include <map>
#include <set>
#include <string>
#include <utility>

namespace lumis::view_detail {

// A node's transform as an OSG matrix (row vectors): scale, then the X, Y, Z rotations, then the
// translation, as the AR scene files always placed their objects.
osg::Matrixd localMatrix(const Transform& transform);

// The defines a node's program is built with: the document's variant, plus SHADOWS when the
// material has it (every drawn object receives the rig's shadow), plus the define of each
// texture slot `textures` sets (slots the material lacks are checked elsewhere).
std::set<std::string> drawnVariant(const MaterialDefinition& material, const std::vector<std::string>& variant,
                                   const std::map<std::string, std::string>& textures = {});

// Writes the uniform of one parameter (u_<name>) on `state`.

// Models by file, shared while a node uses them; a file no node uses any more is dropped.
class ModelCache {
public:
    // The model of `path` for one more user; read from disk when no node holds it (`loaded`
    // counts the reads). Throws lumis::Error from the glTF loader.
    osg::ref_ptr<osg::Node> acquire(const std::string& path, int& loaded);
    // Reads `path` again (its file changed) for the nodes that use it; the caller swaps it in.
    osg::ref_ptr<osg::Node> reload(const std::string& path, int& loaded);
    void release(const std::string& path);
    std::size_t size() const { return models_.size(); }

private:
    std::map<std::string, std::pair<osg::ref_ptr<osg::Node>, int>> models_; // node, users
};

// Programs by material and variant (OSG shares one program between StateSets).
class ProgramCache {
public:
    osg::ref_ptr<osg::Program> get(const MaterialDefinition& material, const std::set<std::string>& variant, int& built);
    void clear() { programs_.clear(); }

private:
    std::map<std::pair<std::string, std::set<std::string>>, osg::ref_ptr<osg::Program>> programs_;
};

} // namespace lumis::view_detail
