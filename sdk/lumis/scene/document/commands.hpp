#pragma once
// Commands: every change to a scene document (docs/scene_document.md). A command remembers what
// it replaced, so a CommandStack can undo and redo it; SceneDocument::apply runs one without
// recording it (scripts at play time). Each checks its input — unknown ids, cycles, the material
// schema's names, arity and ranges — and throws lumis::Error naming the node and what was wrong,
// leaving the document unchanged.
#include <lumis/scene/document/scene_document.hpp>

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace lumis {

class Command {
public:
    virtual ~Command() = default;
    // Changes the document through `edit` (the first time and on redo).
    virtual void apply(DocumentEdit& edit) = 0;
    // Puts back what the last apply replaced.
    virtual void undo(DocumentEdit& edit) = 0;
    // Continuous edits of one thing (a slider drag of one parameter) share a key: inside a
    // gesture, a command whose key equals the previous command's is merged into it. Empty: never.
    virtual std::string mergeKey() const { return {}; }
    // Takes the new value of `later` (same type and mergeKey, already applied) and keeps its
    // own undo state, so undo goes back to before the first of them.
    virtual void mergeWith(const Command& later) { (void)later; }
    // "Set albedo of node 3", for an Edit menu and logs.
    virtual std::string label() const = 0;
};

// ---- The commands. Each stores the new value; apply records the old one for undo.

class SetTransform final : public Command {
public:
    SetTransform(NodeId node, const Transform& transform) : node_(node), new_(transform) {}
    void apply(DocumentEdit& edit) override;
    void undo(DocumentEdit& edit) override;
    std::string mergeKey() const override;
    void mergeWith(const Command& later) override;
    std::string label() const override;

private:
    NodeId node_;
    Transform new_, old_;
};

// One material parameter; nullopt returns it to the schema's default.
class SetParameter final : public Command {
public:
    SetParameter(NodeId node, std::string parameter, std::optional<std::vector<double>> value)
        : node_(node), parameter_(std::move(parameter)), new_(std::move(value)) {}
    void apply(DocumentEdit& edit) override;
    void undo(DocumentEdit& edit) override;
    std::string mergeKey() const override;
    void mergeWith(const Command& later) override;
    std::string label() const override;

private:
    NodeId node_;
    std::string parameter_;
    std::optional<std::vector<double>> new_, old_;
};

// The whole material component (name, variant, parameters); nullopt removes it.
class SetMaterial final : public Command {
public:
    SetMaterial(NodeId node, std::optional<MaterialComponent> material) : node_(node), new_(std::move(material)) {}
    void apply(DocumentEdit& edit) override;
    void undo(DocumentEdit& edit) override;
    std::string label() const override;

private:
    NodeId node_;
    std::optional<MaterialComponent> new_, old_;
};

// The variant of the node's material (its parameters stay).
class SetVariant final : public Command {
public:
    SetVariant(NodeId node, std::vector<std::string> variant) : node_(node), variant_(std::move(variant)) {}
    void apply(DocumentEdit& edit) override;
    void undo(DocumentEdit& edit) override;
    std::string label() const override;

private:
    NodeId node_;
    std::vector<std::string> variant_;
    std::optional<MaterialComponent> old_;
};

// The model component; nullopt removes it.
class SetModel final : public Command {
public:
    SetModel(NodeId node, std::optional<ModelComponent> model) : node_(node), new_(std::move(model)) {}
    void apply(DocumentEdit& edit) override;
    void undo(DocumentEdit& edit) override;
    std::string label() const override;

private:
    NodeId node_;
    std::optional<ModelComponent> new_, old_;
};

class SetVisible final : public Command {
public:
    SetVisible(NodeId node, bool visible) : node_(node), new_(visible) {}
    void apply(DocumentEdit& edit) override;
    void undo(DocumentEdit& edit) override;
    std::string label() const override;

private:
    NodeId node_;
    bool new_, old_ = true;
};

class Rename final : public Command {
public:
    Rename(NodeId node, std::string name) : node_(node), new_(std::move(name)) {}
    void apply(DocumentEdit& edit) override;
    void undo(DocumentEdit& edit) override;
    std::string mergeKey() const override; // typing a name is one step
    void mergeWith(const Command& later) override;
    std::string label() const override;

private:
    NodeId node_;
    std::string new_, old_;
};

// A new node with its components (its id, children and parent fields are ignored: a copy of
// an existing node gets an id of its own) under
// `parent` (kNoNode: a root) at `index` among its children (default: last).
class AddNode final : public Command {
public:
    AddNode(Node node, NodeId parent = kNoNode, std::size_t index = static_cast<std::size_t>(-1))
        : node_(std::move(node)), parent_(parent), index_(index)
    {
        node_.id = kNoNode; // a copy of an existing node gets an id of its own on the first apply
    }
    void apply(DocumentEdit& edit) override;
    void undo(DocumentEdit& edit) override;
    std::string label() const override;
    // The new node's id, once applied (the same on redo).
    NodeId id() const { return node_.id; }

private:
    Node node_;
    NodeId parent_;
    std::size_t index_;
};

// Removes a node and everything under it; undo puts the subtree back with the same ids, at the
// same place.
class RemoveNode final : public Command {
public:
    explicit RemoveNode(NodeId node) : node_(node) {}
    void apply(DocumentEdit& edit) override;
    void undo(DocumentEdit& edit) override;
    std::string label() const override;

private:
    NodeId node_;
    DocumentEdit::Removed removed_;
};

// Moves a node under another (kNoNode: a root) at `index` (default: last). Refused when the new
// parent is the node itself or below it. The local transform is kept.
class Reparent final : public Command {
public:
    Reparent(NodeId node, NodeId parent, std::size_t index = static_cast<std::size_t>(-1))
        : node_(node), parent_(parent), index_(index) {}
    void apply(DocumentEdit& edit) override;
    void undo(DocumentEdit& edit) override;
    std::string label() const override;

private:
    NodeId node_, parent_;
    std::size_t index_;
    NodeId old_parent_ = kNoNode;
    std::size_t old_index_ = 0;
};

// Sets (or replaces) the node's script component; DetachScript removes it.
class AttachScript final : public Command {
public:
    AttachScript(NodeId node, ScriptComponent script) : node_(node), new_(std::move(script)) {}
    void apply(DocumentEdit& edit) override;
    void undo(DocumentEdit& edit) override;
    std::string label() const override;

private:
    NodeId node_;
    ScriptComponent new_;
    std::optional<ScriptComponent> old_;
};

class DetachScript final : public Command {
public:
    explicit DetachScript(NodeId node) : node_(node) {}
    void apply(DocumentEdit& edit) override;
    void undo(DocumentEdit& edit) override;
    std::string label() const override;

private:
    NodeId node_;
    std::optional<ScriptComponent> old_;
};

// One exposed property of the node's script; nullopt returns it to the script's default.
class SetProperty final : public Command {
public:
    SetProperty(NodeId node, std::string property, std::optional<PropertyValue> value)
        : node_(node), property_(std::move(property)), new_(std::move(value)) {}
    void apply(DocumentEdit& edit) override;
    void undo(DocumentEdit& edit) override;
    std::string mergeKey() const override;
    void mergeWith(const Command& later) override;
    std::string label() const override;

private:
    NodeId node_;
    std::string property_;
    std::optional<PropertyValue> new_, old_;
};

// The virtual light component; nullopt removes it.
class SetLight final : public Command {
public:
    SetLight(NodeId node, std::optional<VirtualLightComponent> light) : node_(node), new_(std::move(light)) {}
    void apply(DocumentEdit& edit) override;
    void undo(DocumentEdit& edit) override;
    std::string mergeKey() const override;
    void mergeWith(const Command& later) override;
    std::string label() const override;

private:
    NodeId node_;
    std::optional<VirtualLightComponent> new_, old_;
};

class SetSettings final : public Command {
public:
    explicit SetSettings(SceneSettings settings) : new_(std::move(settings)) {}
    void apply(DocumentEdit& edit) override;
    void undo(DocumentEdit& edit) override;
    std::string mergeKey() const override;
    void mergeWith(const Command& later) override;
    std::string label() const override;

private:
    SceneSettings new_, old_;
};

// Undo and redo over one document. A gesture (beginGesture … endGesture: a slider drag, a gizmo
// move, typing a name) is one undo step however many commands run inside it; consecutive
// commands with the same mergeKey inside it are merged into one, so a drag of 1000 frames keeps
// one command.
class CommandStack {
public:
    explicit CommandStack(SceneDocument& document, std::size_t max_steps = 1000);
    ~CommandStack();
    CommandStack(const CommandStack&) = delete;
    CommandStack& operator=(const CommandStack&) = delete;

    // Applies `command` and records it (dropping what could be redone). Throws lumis::Error when
    // the command is refused; then nothing is recorded and the document is unchanged.
    void execute(std::unique_ptr<Command> command);
    void undo(); // closes an open gesture first; no-op when there is nothing to undo
    void redo();
    bool canUndo() const;
    bool canRedo() const;
    std::string undoLabel() const; // "" when nothing
    std::string redoLabel() const;

    void beginGesture(); // nested gestures join the outer one
    void endGesture();
    bool inGesture() const { return gesture_depth_ > 0; }

    // The "saved" marker: clean while the document is at the step markClean() was called at.
    void markClean();
    bool isClean() const;
    void clear(); // forgets every step (the document stays as it is)
    std::size_t size() const { return steps_.size(); } // undoable steps + redoable ones

private:
    struct Step;
    SceneDocument& doc_;
    std::size_t max_steps_;
    std::vector<std::unique_ptr<Step>> steps_;
    std::size_t done_ = 0;                     // steps_[0, done_) are applied
    std::optional<std::size_t> clean_ = 0;     // done_ at markClean(); nullopt once that step is gone
    int gesture_depth_ = 0;
    bool gesture_open_ = false;                // the gesture has its step at steps_[done_ - 1]
};

} // namespace lumis
