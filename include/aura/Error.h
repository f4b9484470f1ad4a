// Aura's error types: UsageError for bugs in the calling code, the others for
// bad outside input (config, volume files, network).
#pragma once

#include <stdexcept>
#include <string>

namespace aura {

// A bug in the calling code (null node, cycle in the graph, ...). The message
// starts with the function name, e.g. "aura::Graph::AddChild(): ...".
class UsageError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

// A volume or transfer-function file that cannot be read. what() names the
// file, the field and what was expected.
class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A bad aura.cfg. Carries file, line, key (tag or tag.attribute), the bad
// value and what was expected; what() is "file:line: key: message".
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, int line, std::string key, std::string value,
              std::string expected);
  const std::string& File() const { return file_; }
  int Line() const { return line_; }
  const std::string& Key() const { return key_; }
  const std::string& Value() const { return value_; }
  const std::string& Expected() const { return expected_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
  std::string value_;
  std::string expected_;
};

// A failure of the rendering system (no OpenGL context, shader error, ...).
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace aura

// Checks a precondition of the public API; throws aura::UsageError.
#define AURA_ASSERT(cond, message)                         \
  do {                                                     \
    if (!(cond)) throw ::aura::UsageError(message);        \
  } while (false)
