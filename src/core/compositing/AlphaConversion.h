// Premultiplied <-> straight alpha for a whole image: the edges of
// straight-alpha compositing (<SortLast premultiplied="off">). The renderer
// writes premultiplied colour; a slave converts its image before the
// straight `over` (thesis eq. 4.4) and the display converts the final image
// back, so that both sides of every `over` hold what its formula expects.
// docs/compositing/common.md.
#pragma once

#include "aura/Image.h"

namespace aura {

// RGBA8: StraightByte per channel; float: colour / alpha. Colour 0 where
// alpha is 0.
void ToStraightAlpha(Image& image);
// RGBA8: PremultipliedByte per channel (so ToPremultipliedAlpha undoes
// ToStraightAlpha bit for bit); float: colour * alpha.
void ToPremultipliedAlpha(Image& image);

}  // namespace aura
