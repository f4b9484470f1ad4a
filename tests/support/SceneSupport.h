// Small scenes for the processors' tests.
#pragma once

#include <memory>
#include <string>

#include "aura/Appearance.h"
#include "aura/Camera.h"
#include "aura/Geometry.h"
#include "aura/Math.h"
#include "aura/Scene.h"
#include "aura/Shape.h"
#include "aura/Texture.h"

namespace aura::test {

// A Geometry holding one VolumeCube over box with an R8 texture of the given
// size whose voxel (x, y, z) is (x + 3y + 7z) mod 256 / 255.
inline std::shared_ptr<Geometry> VolumeGeometry(const std::string& name, unsigned x, unsigned y, unsigned z,
                                                const Box& box) {
  auto texture = std::make_shared<Texture>(Texture::Format::R8, x, y, z);
  for (unsigned k = 0; k < z; ++k)
    for (unsigned j = 0; j < y; ++j)
      for (unsigned i = 0; i < x; ++i) texture->Pixel(Color(float((i + 3 * j + 7 * k) % 256) / 255.0f), i, j, k);
  auto geometry = std::make_shared<Geometry>(name);
  geometry->AddShape(std::make_shared<VolumeCube>(box));
  geometry->SetAppearance(std::make_shared<Appearance>());
  geometry->GetAppearance()->AddTexture(texture);
  return geometry;
}

// The VolumeCube of a geometry that VolumeGeometry() made.
inline const VolumeCube& CubeOf(const Geometry& geometry) {
  return static_cast<const VolumeCube&>(*geometry.Shapes().at(0));
}

}  // namespace aura::test
