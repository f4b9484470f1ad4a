// The root of the scene graph.
#pragma once

#include <functional>
#include <memory>

#include <glm/glm.hpp>

#include "aura/Graph.h"

namespace aura {

// The root: holds the graphs added by the application and the active camera.
class Scene : public Graph {
 public:
  explicit Scene(std::string name = "scene");
  NodeType Type() const override { return NodeType::Scene; }

  void AddGraph(std::shared_ptr<Node> node) { AddChild(std::move(node)); }
  const std::shared_ptr<Camera>& GetCamera() const { return camera_; }
  void SetCamera(std::shared_ptr<Camera> camera);  // never null
  std::shared_ptr<Node> FindNode(NodeId id) const;  // the camera or a node of the graph

 private:
  std::shared_ptr<Camera> camera_;
};

// Visits node and its subtree depth first, giving each node its world matrix
// (the product of the Transforms above it, its own included).
void Traverse(Node& node, const std::function<void(Node&, const glm::mat4& world)>& visit,
              const glm::mat4& parentWorld = glm::mat4(1.0f));

}  // namespace aura
