// aura.cfg and the command line's overrides on any text: the input up to
// its first NUL is the file, each line after it one "Tag.attribute=value".
// Every step is a value or a ConfigError naming where (the file or the
// command line); an override taken is recorded as the command line's; the
// rules between settings and the ineffective-settings warnings hold for
// whatever was taken, and the frame pattern it accepted fills in.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "aura/Config.h"
#include "aura/Error.h"

namespace {

void check(bool ok) {
  if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const auto nul = input.find('\0');
  aura::Config config;
  try {
    config = aura::ParseConfig(input.substr(0, nul), "fuzz.cfg");
  } catch (const aura::ConfigError& e) {
    check(e.File() == "fuzz.cfg");
    return 0;
  }
  for (std::size_t pos = nul; pos < input.size();) {
    const auto end = std::min(input.find('\n', pos + 1), input.size());
    const std::string assignment = input.substr(pos + 1, end - pos - 1);
    pos = end;
    try {
      aura::ApplyOverride(config, assignment);
      check(config.origins.at(assignment.substr(0, assignment.find('='))) == 0);
    } catch (const aura::ConfigError& e) {
      check(e.File() == "command line");
    }
  }
  try {
    aura::CheckConfigRules(config);
  } catch (const aura::ConfigError&) {
  }
  for (const auto& warning : aura::IneffectiveSettings(config)) check(!warning.empty());
  check(!aura::FramePath(config.display.output, 7).empty());
  return 0;
}
