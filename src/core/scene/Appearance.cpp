#include "aura/Appearance.h"

#include "aura/Error.h"

namespace aura {

void Appearance::AddTexture(std::shared_ptr<Texture> texture) {
  AURA_ASSERT(texture != nullptr, "aura::Appearance::AddTexture(): null texture");
  textures_.push_back(std::move(texture));
}

void Appearance::SetTexture(std::size_t i, std::shared_ptr<Texture> texture) {
  AURA_ASSERT(texture != nullptr, "aura::Appearance::SetTexture(): null texture");
  AURA_ASSERT(i < textures_.size(), "aura::Appearance::SetTexture(): index out of range");
  textures_[i] = std::move(texture);
}

}  // namespace aura
