// The state of a Geometry: textures, transfer function, blending, material.
#pragma once

#include <memory>
#include <vector>

#include "aura/Math.h"

namespace aura {

class Texture;
class TransferFunction;

struct Material {
  Color diffuse{0.8f, 0.8f, 0.8f, 1.0f};
  Color specular{0.2f, 0.2f, 0.2f, 1.0f};
  float shininess = 32.0f;
  bool operator==(const Material&) const = default;
};

class Appearance {
 public:
  // Over: premultiplied back-to-front "over"; None: opaque with depth test.
  enum class Blending : std::uint8_t { Over, None };

  void AddTexture(std::shared_ptr<Texture> texture);
  const std::vector<std::shared_ptr<Texture>>& Textures() const { return textures_; }
  void SetTexture(std::size_t i, std::shared_ptr<Texture> texture);
  void SetTransferFunction(std::shared_ptr<TransferFunction> tf) { tf_ = std::move(tf); }
  const std::shared_ptr<TransferFunction>& GetTransferFunction() const { return tf_; }
  void SetBlending(Blending b) { blending_ = b; }
  Blending GetBlending() const { return blending_; }
  void SetMaterial(const Material& m) { material_ = m; }
  const Material& GetMaterial() const { return material_; }

 private:
  std::vector<std::shared_ptr<Texture>> textures_;
  std::shared_ptr<TransferFunction> tf_;
  Blending blending_ = Blending::Over;
  Material material_;
};

}  // namespace aura
