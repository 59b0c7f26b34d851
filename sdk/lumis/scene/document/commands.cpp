// The commands: each keeps the value it replaced, so undo puts it back through the same checked
// DocumentEdit operation.
#include <lumis/scene/document/commands.hpp>

#include <lumis/core/error.hpp>
#include <lumis/scene/document/detail/document_checks.hpp>

#include <algorithm>

namespace lumis {

using document_detail::describe;

namespace {

std::string nodeKey(const char* what, NodeId node, const std::string& name = {})
{
    return std::string(what) + "/" + std::to_string(node) + (name.empty() ? "" : "/" + name);
}

std::string ofNode(NodeId node) { return " of node " + std::to_string(node); }

std::size_t indexAmongSiblings(const SceneDocument& doc, const Node& n)
{
    const std::vector<NodeId>& list = n.parent == kNoNode ? doc.roots() : doc.node(n.parent)->children;
    return static_cast<std::size_t>(std::find(list.begin(), list.end(), n.id) - list.begin());
}

} // namespace

// ---- SetTransform
void SetTransform::apply(DocumentEdit& edit)
{
    old_ = edit.node(node_).transform;
    edit.setTransform(node_, new_);
}
void SetTransform::undo(DocumentEdit& edit) { edit.setTransform(node_, old_); }
std::string SetTransform::mergeKey() const { return nodeKey("transform", node_); }
void SetTransform::mergeWith(const Command& later) { new_ = static_cast<const SetTransform&>(later).new_; }
std::string SetTransform::label() const { return "Move node " + std::to_string(node_); }

// ---- SetParameter
void SetParameter::apply(DocumentEdit& edit)
{
    const Node& n = edit.node(node_);
    old_.reset();
    if (n.material) {
        const auto it = n.material->parameters.find(parameter_);
        if (it != n.material->parameters.end())
            old_ = it->second;
    }
    edit.setParameter(node_, parameter_, new_);
}
void SetParameter::undo(DocumentEdit& edit) { edit.setParameter(node_, parameter_, old_); }
std::string SetParameter::mergeKey() const { return nodeKey("parameter", node_, parameter_); }
void SetParameter::mergeWith(const Command& later) { new_ = static_cast<const SetParameter&>(later).new_; }
std::string SetParameter::label() const { return "Set " + parameter_ + ofNode(node_); }

// ---- SetMaterial
void SetMaterial::apply(DocumentEdit& edit)
{
    old_ = edit.node(node_).material;
    edit.setMaterial(node_, new_);
}
void SetMaterial::undo(DocumentEdit& edit) { edit.setMaterial(node_, old_); }
std::string SetMaterial::label() const { return (new_ ? "Set the material" : "Remove the material") + ofNode(node_); }

// ---- SetVariant
void SetVariant::apply(DocumentEdit& edit)
{
    const Node& n = edit.node(node_);
    if (!n.material)
        throw Error(describe(n) + " has no material to set the variant of");
    old_ = n.material;
    MaterialComponent material = *n.material;
    material.variant = variant_;
    edit.setMaterial(node_, material);
}
void SetVariant::undo(DocumentEdit& edit) { edit.setMaterial(node_, old_); }
std::string SetVariant::label() const { return "Set the variant" + ofNode(node_); }

// ---- SetModel
void SetModel::apply(DocumentEdit& edit)
{
    old_ = edit.node(node_).model;
    edit.setModel(node_, new_);
}
void SetModel::undo(DocumentEdit& edit) { edit.setModel(node_, old_); }
std::string SetModel::label() const { return (new_ ? "Set the model" : "Remove the model") + ofNode(node_); }

// ---- SetVisible
void SetVisible::apply(DocumentEdit& edit)
{
    old_ = edit.node(node_).visible;
    edit.setVisible(node_, new_);
}
void SetVisible::undo(DocumentEdit& edit) { edit.setVisible(node_, old_); }
std::string SetVisible::label() const { return (new_ ? "Show node " : "Hide node ") + std::to_string(node_); }

// ---- Rename
void Rename::apply(DocumentEdit& edit)
{
    const Node& n = edit.node(node_);
    old_ = n.name;
    edit.rename(node_, new_, n.description);
}
void Rename::undo(DocumentEdit& edit) { edit.rename(node_, old_, edit.node(node_).description); }
std::string Rename::mergeKey() const { return nodeKey("rename", node_); }
void Rename::mergeWith(const Command& later) { new_ = static_cast<const Rename&>(later).new_; }
std::string Rename::label() const { return "Rename node " + std::to_string(node_); }

// ---- AddNode
void AddNode::apply(DocumentEdit& edit)
{
    if (parent_ != kNoNode)
        edit.node(parent_); // before an id is spent on it
    if (node_.id == kNoNode) // the first time; redo brings back the same id
        node_.id = edit.newId();
    node_.parent = parent_;
    node_.children.clear();
    edit.insert({node_}, parent_, index_);
}
void AddNode::undo(DocumentEdit& edit) { edit.remove(node_.id); }
std::string AddNode::label() const { return "Add " + (node_.name.empty() ? std::string("a node") : "'" + node_.name + "'"); }

// ---- RemoveNode
void RemoveNode::apply(DocumentEdit& edit) { removed_ = edit.remove(node_); }
void RemoveNode::undo(DocumentEdit& edit) { edit.insert(removed_.subtree, removed_.parent, removed_.index); }
std::string RemoveNode::label() const { return "Remove node " + std::to_string(node_); }

// ---- Reparent
void Reparent::apply(DocumentEdit& edit)
{
    const Node& n = edit.node(node_);
    old_parent_ = n.parent;
    old_index_ = indexAmongSiblings(edit.document(), n);
    edit.reparent(node_, parent_, index_);
}
void Reparent::undo(DocumentEdit& edit) { edit.reparent(node_, old_parent_, old_index_); }
std::string Reparent::label() const { return "Move node " + std::to_string(node_) + " in the tree"; }

// ---- AttachScript / DetachScript
void AttachScript::apply(DocumentEdit& edit)
{
    old_ = edit.node(node_).script;
    edit.setScript(node_, new_);
}
void AttachScript::undo(DocumentEdit& edit) { edit.setScript(node_, old_); }
std::string AttachScript::label() const { return "Attach " + new_.path + " to node " + std::to_string(node_); }

void DetachScript::apply(DocumentEdit& edit)
{
    const Node& n = edit.node(node_);
    if (!n.script)
        throw Error(describe(n) + " has no script to detach");
    old_ = n.script;
    edit.setScript(node_, std::nullopt);
}
void DetachScript::undo(DocumentEdit& edit) { edit.setScript(node_, old_); }
std::string DetachScript::label() const { return "Detach the script" + ofNode(node_); }

// ---- SetProperty
void SetProperty::apply(DocumentEdit& edit)
{
    const Node& n = edit.node(node_);
    old_.reset();
    if (n.script) {
        const auto it = n.script->properties.find(property_);
        if (it != n.script->properties.end())
            old_ = it->second;
    }
    edit.setProperty(node_, property_, new_);
}
void SetProperty::undo(DocumentEdit& edit) { edit.setProperty(node_, property_, old_); }
std::string SetProperty::mergeKey() const { return nodeKey("property", node_, property_); }
void SetProperty::mergeWith(const Command& later) { new_ = static_cast<const SetProperty&>(later).new_; }
std::string SetProperty::label() const { return "Set " + property_ + ofNode(node_); }

// ---- SetLight
void SetLight::apply(DocumentEdit& edit)
{
    old_ = edit.node(node_).light;
    edit.setLight(node_, new_);
}
void SetLight::undo(DocumentEdit& edit) { edit.setLight(node_, old_); }
std::string SetLight::mergeKey() const { return nodeKey("light", node_); }
void SetLight::mergeWith(const Command& later) { new_ = static_cast<const SetLight&>(later).new_; }
std::string SetLight::label() const { return (new_ ? "Set the light" : "Remove the light") + ofNode(node_); }

// ---- SetSettings
void SetSettings::apply(DocumentEdit& edit)
{
    old_ = edit.document().settings();
    edit.setSettings(new_);
}
void SetSettings::undo(DocumentEdit& edit) { edit.setSettings(old_); }
std::string SetSettings::mergeKey() const { return "settings"; }
void SetSettings::mergeWith(const Command& later) { new_ = static_cast<const SetSettings&>(later).new_; }
std::string SetSettings::label() const { return "Change the scene settings"; }

} // namespace lumis
