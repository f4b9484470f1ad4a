// Internal to the volume loaders: the readers LoadTexture picks by the
// file name (VolumeIO.cpp). Errors are FileErrors "<file>: <field>:
// expected <what>, got <what>" (or "<file>: cannot open: <reason>").
#pragma once

#include <memory>
#include <string>

#include "aura/Volume.h"

namespace aura {

std::shared_ptr<Texture> loadMetaImage(const std::string& path, const VolumeOptions& options);
std::shared_ptr<Texture> loadNrrd(const std::string& path, const VolumeOptions& options);
std::shared_ptr<Texture> loadNifti(const std::string& path, const VolumeOptions& options);

}  // namespace aura
