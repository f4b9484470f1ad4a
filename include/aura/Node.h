// Base class of every scene-graph node.
#pragma once

#include <memory>
#include <string>

#include "aura/Fwd.h"

namespace aura {

enum class NodeType : std::uint8_t { Scene, Graph, Transform, Geometry, Camera, Light };

// Every node has a stable id, unique in the process, that later names it in
// scene deltas; replicas keep the master's ids. Nodes are owned through
// std::shared_ptr; a node has at most one parent (a tree, not a DAG).
class Node : public std::enable_shared_from_this<Node> {
 public:
  explicit Node(std::string name = {});
  virtual ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  NodeId Id() const { return id_; }                // stable id, never 0
  const std::string& Name() const { return name_; }
  void SetName(std::string name) { name_ = std::move(name); }
  virtual NodeType Type() const = 0;
  Graph* Parent() const { return parent_; }        // null for a root or a detached node
  bool IsAncestorOf(const Node& other) const;      // true if other lies below this node

  // Replicas rebuild nodes with the master's ids; nothing else should call this.
  void AssignId(NodeId id);

 private:
  friend class Graph;
  NodeId id_;
  std::string name_;
  Graph* parent_ = nullptr;
};

}  // namespace aura
