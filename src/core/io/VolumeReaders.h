// Internal to the volume loaders: the readers LoadTexture picks by the
// file name (VolumeIO.cpp). Errors are FileErrors "<file>: <field>:
// expected <what>, got <what>" (or "<file>: cannot open: <reason>").
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "aura/Volume.h"

namespace aura {

std::shared_ptr<Texture> loadMetaImage(const std::string& path, const VolumeOptions& options);
std::shared_ptr<Texture> loadNrrd(const std::string& path, const VolumeOptions& options);
std::shared_ptr<Texture> loadNifti(const std::string& path, const VolumeOptions& options);
// DICOM (DicomSeries.cpp): the series in a folder, or in the files given.
std::shared_ptr<Texture> loadDicomFolder(const std::string& folder, const VolumeOptions& options);
std::shared_ptr<Texture> loadDicomFiles(const std::vector<std::string>& files, const VolumeOptions& options);

}  // namespace aura
