// Mode 1 of the sparse encoding (Sparse.h): the bounding rectangle of the
// active pixels, relative to the region's origin, then its packed rows.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "aura/Image.h"
#include "core/compositing/Region.h"
#include "core/compositing/Sparse.h"

namespace aura {

// Appends the rect body of `region` to `out` (which holds the header);
// false if `out` would grow past `limit` bytes (the dense form is smaller
// then).
bool AppendRect(std::vector<std::byte>& out, const Image& image, const Region& region, std::size_t limit);
// Checks a rect body (the bytes after the header): the rectangle, in image
// coordinates, and its pixels; BadSparseRegion otherwise.
EncodedRegion ParseRect(std::span<const std::byte> body, const Region& region, Image::Format format);

}  // namespace aura
