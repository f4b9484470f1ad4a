// A group node: the generic inner node of the scene graph.
#pragma once

#include <memory>
#include <vector>

#include "aura/Node.h"

namespace aura {

// Adding a node that already has a parent moves it (reparenting). Adding a
// node under itself or under one of its descendants is a UsageError.
class Graph : public Node {
 public:
  using Node::Node;
  ~Graph() override;
  NodeType Type() const override { return NodeType::Graph; }

  void AddChild(std::shared_ptr<Node> child);                    // appends, reparenting if needed
  std::shared_ptr<Node> RemoveChild(const Node& child);          // detaches; null if not a child
  const std::vector<std::shared_ptr<Node>>& Children() const { return children_; }
  std::shared_ptr<Node> Find(NodeId id) const;                   // this subtree, depth first

 private:
  std::vector<std::shared_ptr<Node>> children_;
};

}  // namespace aura
