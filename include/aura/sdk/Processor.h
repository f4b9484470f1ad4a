// The extension seam: a step of a viewport's processor chain.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "aura/Config.h"

namespace aura {

class Environment;
struct Frame;

// Bumped whenever Processor, Frame or ProcessorRegistry change incompatibly;
// plugins are refused unless they were built against the same value.
constexpr int kProcessorApiVersion = 1;

// Typed access to a processor's parameters (the extra attributes of its
// <Processor> tag). Each getter documents a default; after doConfigure()
// any attribute that no getter asked for is a ConfigError.
class ProcessorParams {
 public:
  explicit ProcessorParams(const ProcessorConfig& config) : config_(config) {}

  std::string String(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& allowed = {});
  unsigned Unsigned(const std::string& key, unsigned fallback, unsigned min = 0,
                    unsigned max = 0xffffffffu);
  float Float(const std::string& key, float fallback);
  bool Bool(const std::string& key, bool fallback);  // on or off, as everywhere in aura.cfg
  void RejectUnknown() const;
  // A ConfigError at this processor's tag, for values a processor parses itself.
  [[noreturn]] void Fail(const std::string& key, const std::string& value,
                         const std::string& expected) const;

 private:
  const ProcessorConfig& config_;
  std::set<std::string> read_;
};

// Public methods check state, then call the private virtuals, which may
// trust their input (see STYLE.md, "Adding a processor").
class Processor {
 public:
  virtual ~Processor() = default;

  void Configure(const ProcessorConfig& config, Environment& environment);
  void Process(Frame& frame);
  void Finish();  // after the last frame: flush, say goodbye to peers
  const std::string& Name() const { return name_; }
  bool Configured() const { return configured_; }

 private:
  virtual void doConfigure(ProcessorParams& params, Environment& environment);
  virtual void doProcess(Frame& frame) = 0;
  virtual void doFinish();

  std::string name_;
  bool configured_ = false;
};

// Processors by name (the lower_snake name used in aura.cfg).
class ProcessorRegistry {
 public:
  using Factory = std::function<std::unique_ptr<Processor>()>;

  template <class T>
  void add(const std::string& name) {
    addFactory(name, [] { return std::make_unique<T>(); });
  }
  void addFactory(const std::string& name, Factory factory);  // a taken name is a UsageError
  bool contains(const std::string& name) const { return factories_.count(name) != 0; }
  // An unknown name is a ConfigError that lists the known names.
  std::unique_ptr<Processor> create(const ProcessorConfig& config) const;
  std::vector<std::string> names() const;

 private:
  std::map<std::string, Factory> factories_;
};

}  // namespace aura
