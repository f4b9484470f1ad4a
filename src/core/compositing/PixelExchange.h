// How the strategies send and receive pixels: in the form the sparse
// setting names, blended where they arrive.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "aura/Image.h"
#include "core/compositing/Communicator.h"
#include "core/compositing/Compositor.h"
#include "core/compositing/Region.h"
#include "core/compositing/StrategyTable.h"

namespace aura {

struct CompositeContext;  // CompositingStrategy.h
class LinkModel;         // LinkModel.h

// compress="auto": the byte after a message's bytes.
inline constexpr std::byte kDenseMarker{0};
inline constexpr std::byte kLz4Marker{1};

// The message from `from` with `tag`, which must hold `region`'s pixels in
// `format`: NetError "rank 0: rank 2 sent 100 bytes for region 8x8+0+0
// (RGBA8), expected 256" otherwise.
std::vector<std::byte> ReceiveRegion(Communicator& comm, int from, std::uint32_t tag, const Region& region,
                                     Image::Format format);

// One rank's pixel messages in a frame, in the form ctx.sparse names. Off:
// packed rows (PackRegion), blended with Compositor::Over after
// ReceiveRegion's size check. Rect and Rle: EncodeRegion's form, blended on
// it (Compositor::OverEncoded). Those also keep the bounding rectangle of
// the image's pixels with alpha != 0 inside the region last received into
// (ActiveBounds once per new region, grown by what arrives), so that a piece
// arriving where the image is still transparent is pasted (PasteEncoded)
// instead of blended: the same pixels, bit for bit when premultiplied.
// With ctx.compress Lz4 every message is an LZ4 block of that form
// (core/base/Lz4.h), decompressed to at most the region's dense size. With
// Auto, ctx.links decides per message, and a last byte says which it is
// (kDenseMarker or kLz4Marker).
class PixelExchange {
 public:
  PixelExchange(Image& image, const CompositeContext& ctx, const Compositor& compositor);
  void Send(int rank, std::uint32_t tag, const Region& region);
  // Composites `region`'s pixels from `rank` on `side`. NetError naming the
  // rank if they have the wrong size (Off) or are malformed (Rect, Rle, LZ4):
  // "rank 0: rank 2 sent a bad sparse region 8x8+0+0 (RGBA8): mode 7 (...)".
  void Receive(int rank, std::uint32_t tag, const Region& region, Side side);

 private:
  Image& image_;
  Communicator& comm_;
  const Compositor& compositor_;
  // The message's bytes, decompressed (Lz4) to at most `maxBytes`.
  std::vector<std::byte> receive(int rank, std::uint32_t tag, const Region& region, std::size_t maxBytes);
  [[noreturn]] void bad(int rank, const std::string& what) const;

  Sparse sparse_;
  Compress compress_;
  LinkModel* links_;
  Region known_;   // the region whose active pixels `active_` bounds
  Region active_;  // holds every pixel of image_ inside known_ with alpha != 0
};

}  // namespace aura
