// Internal to the ParaView presets: colour interpolation in the colour
// spaces of VTK's vtkColorTransferFunction (RGB in [0, 1], sRGB for Lab).
#pragma once

#include <glm/glm.hpp>

namespace aura {

enum class ColorSpace { Rgb, Hsv, Lab, Diverging };

// The colour a fraction s of the way from a to b: straight in RGB; in HSV
// (hue the short way round when hsvWrap); in CIE L*a*b*; or Moreland's
// diverging interpolation through Msh, with a white midpoint between two
// distinct saturated colours ("Diverging Color Maps for Scientific
// Visualization", 2009).
glm::vec3 interpolateColor(ColorSpace space, const glm::vec3& a, const glm::vec3& b, double s, bool hsvWrap);

}  // namespace aura
