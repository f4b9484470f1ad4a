// Pre-integrated transfer functions (Engel, Kraus and Ertl 2001), in a form
// that does not depend on the sample distance, so changing the sampling
// never rebuilds the table (docs/rendering.md).
#pragma once

#include <glm/glm.hpp>
#include <vector>

#include "aura/Math.h"

namespace aura {

// Entry (front, back) of an n x n table (front fastest) describes a ray
// segment along which the value runs linearly from entry `front` to entry
// `back` of table (n premultiplied RGBA entries, TransferFunction::Table):
// alpha is the mean extinction per opacity unit, tau = -ln(1 - a) averaged
// over the values the segment crosses, and rgb the straight colour averaged
// with the extinction as weight. A segment of length L opacity units then
// has opacity 1 - exp(-alpha L) and premultiplied colour rgb times that. A
// segment that crosses only clear entries has alpha exactly 0.
std::vector<glm::vec4> PreIntegrate(const std::vector<Color>& table);

}  // namespace aura
