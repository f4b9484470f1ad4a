#include "aura/Geometry.h"

#include "aura/Error.h"

namespace aura {

void Geometry::AddShape(std::shared_ptr<Shape> shape) {
  AURA_ASSERT(shape != nullptr, "aura::Geometry::AddShape(): null shape");
  shapes_.push_back(std::move(shape));
}

}  // namespace aura
