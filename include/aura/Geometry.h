// A leaf node: Shape(s) drawn with one Appearance.
#pragma once

#include <memory>
#include <vector>

#include "aura/Appearance.h"
#include "aura/Node.h"
#include "aura/Shape.h"

namespace aura {

class Geometry : public Node {
 public:
  using Node::Node;
  NodeType Type() const override { return NodeType::Geometry; }

  void AddShape(std::shared_ptr<Shape> shape);
  void ClearShapes() { shapes_.clear(); }
  const std::vector<std::shared_ptr<Shape>>& Shapes() const { return shapes_; }
  void SetAppearance(std::shared_ptr<Appearance> a) { appearance_ = std::move(a); }
  const std::shared_ptr<Appearance>& GetAppearance() const { return appearance_; }

 private:
  std::vector<std::shared_ptr<Shape>> shapes_;
  std::shared_ptr<Appearance> appearance_;
};

}  // namespace aura
