// Internal to the volume loaders: reading volume and data files. A file
// that cannot be opened throws "<file>: cannot open: <reason>", or
// "<referencedAs>: cannot open "<file>": <reason>" for a data file that a
// header names (referencedAs is e.g. "x.mhd: ElementDataFile"). Only
// regular files are opened: a FIFO or a device would block or never end.
#pragma once

#include <cstddef>
#include <fstream>
#include <span>
#include <string>
#include <vector>

#include "aura/Volume.h"

namespace aura {

std::ifstream openVolumeFile(const std::string& file, const std::string& referencedAs = "");
std::size_t fileSize(std::ifstream& in);
// Reads exactly out.size() bytes from offset on; "<file>: cannot read: <reason>".
void readRange(std::ifstream& in, const std::string& file, std::size_t offset, std::span<std::byte> out);

// A whole file's bytes.
std::vector<std::byte> readFileBytes(const std::string& file, const std::string& referencedAs = "");

// The data file that header names in field, relative to the header's folder.
// Unless options.allowDataOutsideHeaderFolder, a name that is absolute or
// leads out of that folder (through "..", or a symbolic link that points
// out) throws "<header>: <field>: expected a file in the header's folder,
// got "<name>" (...)" before the file is opened.
std::string dataFilePath(const std::string& header, const std::string& field, const std::string& name,
                         const VolumeOptions& options);

}  // namespace aura
