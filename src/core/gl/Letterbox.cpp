#include "core/gl/Letterbox.h"

#include <algorithm>

namespace aura {

Letterbox Letterbox::Fit(double imageWidth, double imageHeight, double windowWidth, double windowHeight) {
  if (imageWidth <= 0 || imageHeight <= 0 || windowWidth <= 0 || windowHeight <= 0)
    return {0, 0, windowWidth, windowHeight};
  const double scale = std::min(windowWidth / imageWidth, windowHeight / imageHeight);
  const double width = imageWidth * scale, height = imageHeight * scale;
  return {(windowWidth - width) / 2, (windowHeight - height) / 2, width, height};
}

void Letterbox::ToImage(double imageWidth, double imageHeight, double& px, double& py) const {
  if (width <= 0 || height <= 0) return;
  px = std::clamp((px - x) * imageWidth / width, 0.0, imageWidth);
  py = std::clamp((py - y) * imageHeight / height, 0.0, imageHeight);
}

}  // namespace aura
