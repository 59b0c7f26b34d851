#pragma once
// The selected nodes: a click selects one, ctrl+click adds or removes one; the primary node is
// the last one selected (the inspector shows it, the gizmo sits on it). Nodes removed from the
// document leave the selection (it listens to the document's changes).
#include <lumis/scene/document/scene_document.hpp>

#include <vector>

namespace lumis::editor {

class Selection {
public:
    // Follows `document` until destroyed; the document must outlive it.
    explicit Selection(SceneDocument& document);
    ~Selection();
    Selection(const Selection&) = delete;
    Selection& operator=(const Selection&) = delete;

    void select(NodeId id); // only this one (kNoNode: clears); ignored for an id the document lacks
    void toggle(NodeId id); // ctrl+click: adds it as primary, or removes it
    void add(NodeId id);    // adds it as primary (already selected: becomes primary)
    void remove(NodeId id);
    void clear();

    bool contains(NodeId id) const;
    bool empty() const { return nodes_.empty(); }
    NodeId primary() const { return nodes_.empty() ? kNoNode : nodes_.back(); }
    const std::vector<NodeId>& nodes() const { return nodes_; } // in selection order, primary last
    // The selected nodes none of whose ancestors is selected, in document order: what duplicate,
    // delete and a move act on (a selected child moves with its selected parent).
    std::vector<NodeId> topLevel() const;
    // Changes whenever the selection does (a panel redraws on it).
    unsigned long long version() const { return version_; }

private:
    SceneDocument& document_;
    int subscription_ = 0;
    std::vector<NodeId> nodes_;
    unsigned long long version_ = 0;
};

} // namespace lumis::editor
