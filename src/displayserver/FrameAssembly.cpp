#include "displayserver/FrameAssembly.h"

#include <algorithm>
#include <cstring>
#include <utility>

#include "core/base/Bytes.h"
#include "core/compositing/AlphaConversion.h"

namespace aura {
namespace {

// How many finished frame numbers are remembered to recognise late pieces.
constexpr std::size_t kRememberedFrames = 256;

const char* formatName(Image::Format format) { return format == Image::Format::RGBA8 ? "RGBA8" : "RGBA32F"; }
std::string sizeText(unsigned w, unsigned h) { return std::to_string(w) + "x" + std::to_string(h); }

// A piece carries depth if its first tile does; check() holds the rest to it.
bool hasDepth(const DisplayPiece& piece) { return !piece.tiles.empty() && !piece.tiles[0].depth.empty(); }

}  // namespace

std::string FrameAssembly::Dropped::Describe() const {
  std::string text = "frame " + std::to_string(frame) + " incomplete after " + std::to_string(age.count()) +
                     " ms: missing ranks ";
  for (std::size_t i = 0; i < missing.size(); ++i) text += (i ? ", " : "") + std::to_string(missing[i]);
  return text;
}

std::vector<std::uint32_t> FrameAssembly::Missing(std::uint64_t frame, std::uint32_t worldSize) const {
  const auto it = frames_.find(frame);
  std::vector<std::uint32_t> missing;
  for (std::uint32_t r = 0; r < worldSize; ++r)
    if (it == frames_.end() || !it->second.byRank.contains(r)) missing.push_back(r);
  return missing;
}

FrameAssembly::FrameAssembly(Options options) : options_(options), cpuCompositor_(options.alpha) {}

void FrameAssembly::check(std::uint64_t frame, const DisplayPiece& piece, const Pending* existing) const {
  const std::string who = "frame " + std::to_string(frame) + ": rank " + std::to_string(piece.rank);
  if (piece.rank >= piece.worldSize)
    throw DecodeError(who + " is outside the world of " + std::to_string(piece.worldSize) + " ranks");
  if (piece.worldSize > kMaxWorldSize)
    throw DecodeError(who + " says the world has " + std::to_string(piece.worldSize) + " ranks (at most " +
                      std::to_string(kMaxWorldSize) + ")");
  if (existing && existing->byRank.contains(piece.rank)) throw DecodeError(who + " sent its tiles twice");
  if (options_.expectWorldSize != 0 && piece.worldSize != options_.expectWorldSize)
    throw DecodeError(who + " says the world has " + std::to_string(piece.worldSize) + " ranks, expected " +
                      std::to_string(options_.expectWorldSize));
  if (existing && piece.worldSize != existing->worldSize)
    throw DecodeError(who + " says the world has " + std::to_string(piece.worldSize) +
                      " ranks, the frame's first piece said " + std::to_string(existing->worldSize));
  if (piece.width == 0 || piece.height == 0 || piece.width > kMaxDisplaySize || piece.height > kMaxDisplaySize)
    throw DecodeError(who + ": image size " + sizeText(piece.width, piece.height) + " (expected 1.." +
                      std::to_string(kMaxDisplaySize) + " each)");
  if (existing && (piece.width != existing->width || piece.height != existing->height ||
                   piece.format != existing->format))
    throw DecodeError(who + " sends a " + sizeText(piece.width, piece.height) + " " + formatName(piece.format) +
                      " image, the frame's first piece is " + sizeText(existing->width, existing->height) + " " +
                      formatName(existing->format));
  const bool depth = hasDepth(piece);
  if (existing && depth != existing->depth)
    throw DecodeError(who + (depth ? " sends depth, the frame's first piece does not"
                                   : " sends no depth, the frame's first piece does"));
  const Region whole{0, 0, piece.width, piece.height};
  if (depth && (piece.tiles.size() != 1 || piece.tiles[0].region != whole))
    throw DecodeError(who + ": a piece with depth holds " +
                      (piece.tiles.size() != 1 ? std::to_string(piece.tiles.size()) + " tiles"
                                               : "the tile " + piece.tiles[0].region.ToString()) +
                      " (expected one tile, of the whole " + sizeText(piece.width, piece.height) + " image)");
  for (std::size_t i = 0; i < piece.tiles.size(); ++i) {
    const Tile& t = piece.tiles[i];
    const std::string which = who + ": tile " + std::to_string(i) + ": ";
    if (t.pixels.GetFormat() != piece.format)
      throw DecodeError(which + "format " + formatName(t.pixels.GetFormat()) + ", the frame is " +
                        formatName(piece.format));
    if (t.pixels.Width() != t.region.w || t.pixels.Height() != t.region.h)
      throw DecodeError(which + sizeText(t.pixels.Width(), t.pixels.Height()) + " pixels for region " +
                        t.region.ToString());
    if (!Contains(whole, t.region))
      throw DecodeError(which + "region " + t.region.ToString() + " is outside the " +
                        sizeText(piece.width, piece.height) + " image");
    if (t.layer < Tile::kFinalLayer)
      throw DecodeError(which + "layer " + std::to_string(t.layer) + " (expected -1 or a position >= 0)");
    if (t.depth.size() != (depth ? t.region.Pixels() : 0))
      throw DecodeError(which + std::to_string(t.depth.size()) + " depths for region " + t.region.ToString());
  }
}

FrameAssembly::Result FrameAssembly::Add(std::uint64_t frame, DisplayPiece piece, Clock::time_point now) {
  if (const auto done = finished_.find(frame); done != finished_.end()) {
    // Checked even when ignored, so the caller can trust what it names.
    check(frame, piece, nullptr);
    if (!done->second) return Result{Status::Late, {}};
    // Every rank of a completed frame has delivered: this one again.
    throw DecodeError("frame " + std::to_string(frame) + ": rank " + std::to_string(piece.rank) +
                      " sent its tiles twice");
  }
  const auto it = frames_.find(frame);
  check(frame, piece, it == frames_.end() ? nullptr : &it->second);

  if (it == frames_.end() && frames_.size() >= options_.maxInFlight) {
    const auto oldest = std::min_element(frames_.begin(), frames_.end(), [](const auto& a, const auto& b) {
      return a.second.started < b.second.started;
    });
    evicted_.push_back(drop(oldest->first, oldest->second, now));
    remember(oldest->first, false);
    frames_.erase(oldest);
  }
  // The first piece starts the frame (the thesis' clear).
  auto [at, started] = frames_.try_emplace(frame);
  Pending& pending = at->second;
  if (started) pending = Pending{now, piece.worldSize, piece.width, piece.height, piece.format, hasDepth(piece), {}};
  pending.byRank.emplace(piece.rank, std::move(piece.tiles));
  if (pending.byRank.size() < pending.worldSize) return Result{Status::Pending, {}};

  Result result{Status::Complete, assemble(pending)};
  frames_.erase(at);
  remember(frame, true);
  return result;
}

Image FrameAssembly::assemble(Pending& pending) {
  // byRank is ordered by rank: a depth frame's tiles are rank 0, 1, ...
  std::vector<Tile> tiles;
  for (auto& [rank, list] : pending.byRank)
    for (Tile& t : list) tiles.push_back(std::move(t));
  const Compositor& compositor = options_.compositor ? *options_.compositor : cpuCompositor_;
  const DepthCompositor& depth = options_.depthCompositor ? *options_.depthCompositor : cpuDepthCompositor_;
  Image image = pending.depth ? depth.Resolve(pending.width, pending.height, pending.format, tiles)
                              : AssembleFinalImage(pending.width, pending.height, pending.format, tiles, compositor);
  if (options_.alpha == AlphaMode::Straight) {
    // The slaves composited straight colour (ToStraightAlpha): back to the
    // premultiplied image that the background and the PNG writer expect.
    ToPremultipliedAlpha(image);
    static const CpuCompositor premultiplied;
    premultiplied.OverBackground(image, options_.background);
    return image;
  }
  compositor.OverBackground(image, options_.background);
  return image;
}

FrameAssembly::Dropped FrameAssembly::drop(std::uint64_t frame, const Pending& pending, Clock::time_point now) const {
  Dropped d{frame, std::chrono::duration_cast<std::chrono::milliseconds>(now - pending.started), {}};
  for (std::uint32_t rank = 0; rank < pending.worldSize; ++rank)
    if (!pending.byRank.contains(rank)) d.missing.push_back(rank);
  return d;
}

void FrameAssembly::remember(std::uint64_t frame, bool completed) {
  finished_[frame] = completed;
  if (finished_.size() > kRememberedFrames) finished_.erase(finished_.begin());
}

std::vector<FrameAssembly::Dropped> FrameAssembly::Expire(Clock::time_point now) {
  std::vector<Dropped> out = std::move(evicted_);
  evicted_.clear();
  std::vector<std::pair<Clock::time_point, std::uint64_t>> late;
  for (const auto& [frame, pending] : frames_)
    if (now - pending.started >= options_.timeout) late.emplace_back(pending.started, frame);
  std::sort(late.begin(), late.end());
  for (const auto& [started, frame] : late) {
    out.push_back(drop(frame, frames_.at(frame), now));
    frames_.erase(frame);
    remember(frame, false);
  }
  return out;
}

}  // namespace aura
