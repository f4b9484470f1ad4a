#include "aura/Node.h"

#include <atomic>
#include <string>

#include "aura/Error.h"
#include "aura/Graph.h"

namespace aura {
namespace {

// Ids only need to be unique within a process; replicas take the master's
// ids through AssignId, which also moves the counter past them.
std::atomic<NodeId> nextId{1};

}  // namespace

Node::Node(std::string name) : id_(nextId.fetch_add(1)), name_(std::move(name)) {}

Node::~Node() = default;

bool Node::IsAncestorOf(const Node& other) const {
  for (const Graph* p = other.Parent(); p != nullptr; p = p->Parent())
    if (p == this) return true;
  return false;
}

void Node::AssignId(NodeId id) {
  AURA_ASSERT(id != 0, "aura::Node::AssignId(): id 0 is reserved");
  AURA_ASSERT(id <= kMaxAssignedId, "aura::Node::AssignId(): id " + std::to_string(id) + " is above 2^63-1");
  id_ = id;
  NodeId seen = nextId.load();
  while (seen <= id && !nextId.compare_exchange_weak(seen, id + 1)) {
  }
}

}  // namespace aura
