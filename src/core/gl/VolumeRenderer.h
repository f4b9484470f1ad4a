// A way of drawing a frame's volumes: one implementation per method, each
// a file pair beside this one (RaycastRenderer: ray casting;
// SliceRenderer: view-aligned slicing).
#pragma once

#include "aura/Config.h"

namespace aura {

class SceneItems;
struct View;

// The SceneRenderer has cleared the framebuffer, drawn the meshes, set the
// depth test (on when there are meshes) and guarded the GL state: a method
// sets what it needs and may leave it changed (textures only on the
// GpuCache's units). The volumes' textures and tables are in items,
// uploaded by the GpuCache.
class VolumeRenderer {
 public:
  virtual ~VolumeRenderer() = default;

  // Draws items.Volumes(), which are ordered back to front, over the
  // framebuffer with premultiplied "over", without depth writes, as
  // settings (the <Renderer> switches) say.
  virtual void Draw(const View& view, const SceneItems& items, const Config::Renderer& settings) = 0;
};

}  // namespace aura
