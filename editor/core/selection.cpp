#include <editor/core/selection.hpp>

#include <algorithm>

namespace lumis::editor {

Selection::Selection(SceneDocument& document) : document_(document)
{
    subscription_ = document_.subscribe([this](const Change& change) {
        if (change.kind == ChangeKind::NodeRemoved)
            remove(change.node);
    });
}

Selection::~Selection() { document_.unsubscribe(subscription_); }

void Selection::select(NodeId id)
{
    if (id != kNoNode && !document_.node(id))
        return;
    if (id == kNoNode ? nodes_.empty() : (nodes_.size() == 1 && nodes_[0] == id))
        return;
    nodes_.clear();
    if (id != kNoNode)
        nodes_.push_back(id);
    ++version_;
}

void Selection::toggle(NodeId id)
{
    if (contains(id))
        remove(id);
    else
        add(id);
}

void Selection::add(NodeId id)
{
    if (id == kNoNode || !document_.node(id))
        return;
    if (!nodes_.empty() && nodes_.back() == id)
        return;
    nodes_.erase(std::remove(nodes_.begin(), nodes_.end(), id), nodes_.end());
    nodes_.push_back(id);
    ++version_;
}

void Selection::remove(NodeId id)
{
    const auto it = std::find(nodes_.begin(), nodes_.end(), id);
    if (it == nodes_.end())
        return;
    nodes_.erase(it);
    ++version_;
}

void Selection::clear() { select(kNoNode); }

bool Selection::contains(NodeId id) const { return std::find(nodes_.begin(), nodes_.end(), id) != nodes_.end(); }

std::vector<NodeId> Selection::topLevel() const
{
    std::vector<NodeId> out;
    document_.forEachNode([&](const Node& n) {
        if (!contains(n.id))
            return;
        for (NodeId up = n.parent; up != kNoNode; up = document_.node(up)->parent)
            if (contains(up))
                return;
        out.push_back(n.id);
    });
    return out;
}

} // namespace lumis::editor
