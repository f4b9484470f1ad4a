// Internal to the transfer-function files: ParaView's colour-map/opacity
// presets (JSON, as ParaView's "Save preset" and "Export" write them).
#pragma once

#include <span>
#include <string>

#include "aura/TransferFunction.h"

namespace aura {

// The preset called name among the presets in the JSON text of file (the
// first one when name is empty). Errors are FileErrors naming the file,
// the preset and the field (docs/transfer-functions.md).
TransferFunction parseParaViewPreset(const std::string& file, std::span<const std::byte> json,
                                     const std::string& name);

}  // namespace aura
