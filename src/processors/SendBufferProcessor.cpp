#include "processors/SendBufferProcessor.h"

#include <algorithm>
#include <chrono>

#include "aura/Environment.h"
#include "aura/Error.h"
#include "aura/sdk/Frame.h"
#include "aura/sdk/RenderTarget.h"
#include "core/ClusterSession.h"
#include "core/net/Connection.h"
#include "displayserver/FrameAssembly.h"

namespace aura {

SendBufferProcessor::SendBufferProcessor() = default;
SendBufferProcessor::~SendBufferProcessor() = default;

void SendBufferProcessor::doConfigure(ProcessorParams& params, Environment& environment) {
  session_ = environment.Cluster();
  if (!session_) params.Fail("name", "send_buffer", "a slave chain: send_buffer runs only in aura-slave");
  const Config& config = environment.GetConfig();
  const std::string file = config.file.empty() ? "aura.cfg" : config.file;
  if (config.sortLast.mode != "normal")
    throw ConfigError(file, 0, "SortLast.mode", config.sortLast.mode,
                      "normal (the only mode send_buffer composites with so far; see docs/processors/send_buffer.md)");
  if (config.server.display.empty())
    throw ConfigError(file, 0, "Server.display", "",
                      "the host:port of aura-display, which send_buffer sends pixels to (aura-launch --display sets it)");
  const net::Endpoint ep = net::ParseEndpoint(config.server.display);
  net::Hello self;
  self.role = net::Role::Slave;
  self.token = net::SessionToken(config);
  self.name = "slave " + std::to_string(session_->Rank());
  display_ = net::Connection::Connect(ep.host, ep.port, self, std::chrono::milliseconds(config.server.timeoutMs),
                                      config.server.maxMessageBytes);
}

void SendBufferProcessor::doProcess(Frame& frame) {
  if (!frame.image) frame.image = frame.target.ReadColor();
  const auto& order = session_->Visibility();
  const auto at = std::find(order.begin(), order.end(), session_->Rank());
  AURA_ASSERT(at != order.end(), "aura::SendBufferProcessor: no visibility order (put sort_last before opengl)");
  DisplayPiece piece;
  piece.rank = session_->Rank();
  piece.worldSize = session_->WorldSize();
  piece.width = frame.image->Width();
  piece.height = frame.image->Height();
  piece.format = frame.image->GetFormat();
  piece.tiles.push_back(Tile{Region{0, 0, piece.width, piece.height}, *frame.image, int(at - order.begin())});
  display_->Send(PackDisplayTiles(piece, frame.number));
}

void SendBufferProcessor::doFinish() { display_->Close(); }

}  // namespace aura
