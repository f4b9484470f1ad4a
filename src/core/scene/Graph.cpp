#include "aura/Graph.h"

#include <algorithm>

#include "aura/Error.h"

namespace aura {

Graph::~Graph() {
  for (auto& child : children_) child->parent_ = nullptr;
}

void Graph::AddChild(std::shared_ptr<Node> child) {
  AURA_ASSERT(child != nullptr, "aura::Graph::AddChild(): null node");
  AURA_ASSERT(child.get() != this && !child->IsAncestorOf(*this),
              "aura::Graph::AddChild(): node would become its own ancestor");
  if (child->parent_ == this) return;
  if (child->parent_ != nullptr) child->parent_->RemoveChild(*child);
  child->parent_ = this;
  children_.push_back(std::move(child));
}

std::shared_ptr<Node> Graph::RemoveChild(const Node& child) {
  auto it = std::find_if(children_.begin(), children_.end(),
                         [&](const auto& c) { return c.get() == &child; });
  if (it == children_.end()) return nullptr;
  std::shared_ptr<Node> removed = std::move(*it);
  children_.erase(it);
  removed->parent_ = nullptr;
  return removed;
}

std::shared_ptr<Node> Graph::Find(NodeId id) const {
  for (const auto& child : children_) {
    if (child->Id() == id) return child;
    if (auto* g = dynamic_cast<const Graph*>(child.get()))
      if (auto found = g->Find(id)) return found;
  }
  return nullptr;
}

}  // namespace aura
