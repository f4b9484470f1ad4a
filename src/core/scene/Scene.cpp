#include "aura/Scene.h"

#include "aura/Camera.h"
#include "aura/Error.h"
#include "aura/Transform.h"

namespace aura {

Scene::Scene(std::string name) : Graph(std::move(name)), camera_(std::make_shared<Camera>("camera")) {}

void Scene::SetCamera(std::shared_ptr<Camera> camera) {
  AURA_ASSERT(camera != nullptr, "aura::Scene::SetCamera(): null camera");
  camera_ = std::move(camera);
}

std::shared_ptr<Node> Scene::FindNode(NodeId id) const {
  if (camera_->Id() == id) return camera_;
  return Find(id);
}

void Traverse(Node& node, const std::function<void(Node&, const glm::mat4&)>& visit,
              const glm::mat4& parentWorld) {
  glm::mat4 world = parentWorld;
  if (auto* t = dynamic_cast<Transform*>(&node)) world = parentWorld * t->Matrix();
  visit(node, world);
  if (auto* g = dynamic_cast<Graph*>(&node))
    for (const auto& child : g->Children()) Traverse(*child, visit, world);
}

}  // namespace aura
