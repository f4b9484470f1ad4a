// Internal to the volume loaders: reading volume and data files. A file
// that cannot be opened throws "<file>: cannot open: <reason>", or
// "<referencedAs>: cannot open "<file>": <reason>" for a data file that a
// header names (referencedAs is e.g. "x.mhd: ElementDataFile").
#pragma once

#include <cstddef>
#include <fstream>
#include <span>
#include <string>
#include <vector>

namespace aura {

std::ifstream openVolumeFile(const std::string& file, const std::string& referencedAs = "");
std::size_t fileSize(std::ifstream& in);
// Reads exactly out.size() bytes from offset on; "<file>: cannot read: <reason>".
void readRange(std::ifstream& in, const std::string& file, std::size_t offset, std::span<std::byte> out);

// A whole file's bytes.
std::vector<std::byte> readFileBytes(const std::string& file, const std::string& referencedAs = "");

// Resolves a data file named in a header relative to the header's folder.
std::string siblingPath(const std::string& header, const std::string& name);

}  // namespace aura
