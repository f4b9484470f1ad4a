#include "aura/Error.h"

namespace aura {
namespace {

std::string describe(const std::string& file, int line, const std::string& key,
                     const std::string& value, const std::string& expected) {
  std::string where = file + ":" + std::to_string(line) + ": " + key + ": ";
  if (value.empty()) return where + expected;
  return where + "bad value \"" + value + "\" (expected " + expected + ")";
}

}  // namespace

ConfigError::ConfigError(std::string file, int line, std::string key, std::string value,
                         std::string expected)
    : std::runtime_error(describe(file, line, key, value, expected)),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)),
      value_(std::move(value)),
      expected_(std::move(expected)) {}

}  // namespace aura
