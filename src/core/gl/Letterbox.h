// Where a frame goes in a window of another aspect: scaled to fit, centred,
// black bars on the two sides that are left. The window shows it so
// (GlfwContext) and maps the pointer back through it (WindowViewer).
#pragma once

namespace aura {

struct Letterbox {
  // Window pixels from the top left: the image's corner and size.
  double x = 0, y = 0, width = 0, height = 0;

  // An empty image or window gives the whole window (nothing to fit).
  static Letterbox Fit(double imageWidth, double imageHeight, double windowWidth, double windowHeight);
  // A window position to image pixels from the top left. One over a bar is
  // clamped to the image's nearest edge: a drag that leaves the image goes
  // on along its edge, and a release there still counts.
  void ToImage(double imageWidth, double imageHeight, double& px, double& py) const;
};

}  // namespace aura
