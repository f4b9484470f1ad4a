#include "aura/sdk/Processor.h"

#include <algorithm>
#include <charconv>

#include "aura/Error.h"

namespace aura {
namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

void ProcessorParams::Fail(const std::string& key, const std::string& value,
                           const std::string& expected) const {
  throw ConfigError(config_.file, config_.line, config_.name + "." + key, value, expected);
}

std::string ProcessorParams::String(const std::string& key, const std::string& fallback,
                                    const std::vector<std::string>& allowed) {
  read_.insert(key);
  auto it = config_.params.find(key);
  if (it == config_.params.end()) return fallback;
  if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), it->second) == allowed.end())
    Fail(key, it->second, "one of: " + joined(allowed));
  return it->second;
}

unsigned ProcessorParams::Unsigned(const std::string& key, unsigned fallback, unsigned min, unsigned max) {
  read_.insert(key);
  auto it = config_.params.find(key);
  if (it == config_.params.end()) return fallback;
  const std::string& s = it->second;
  unsigned v = 0;
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size() || v < min || v > max)
    Fail(key, s, "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  return v;
}

float ProcessorParams::Float(const std::string& key, float fallback) {
  read_.insert(key);
  auto it = config_.params.find(key);
  if (it == config_.params.end()) return fallback;
  const std::string& s = it->second;
  float v = 0;
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size()) Fail(key, s, "a number");
  return v;
}

bool ProcessorParams::Bool(const std::string& key, bool fallback) {
  return String(key, fallback ? "on" : "off", {"on", "off"}) == "on";
}

void ProcessorParams::RejectUnknown() const {
  for (const auto& [key, value] : config_.params) {
    if (read_.count(key)) continue;
    const std::vector<std::string> known(read_.begin(), read_.end());
    throw ConfigError(config_.file, config_.line, config_.name + "." + key, "",
                      known.empty() ? "unknown parameter (" + config_.name + " takes no parameters)"
                                    : "unknown parameter (expected one of: " + joined(known) + ")");
  }
}

void Processor::doConfigure(ProcessorParams&, Environment&) {}

void Processor::doFinish() {}

void Processor::Finish() {
  AURA_ASSERT(configured_, "aura::Processor::Finish(): called before Configure()");
  doFinish();
}

void Processor::Configure(const ProcessorConfig& config, Environment& environment) {
  AURA_ASSERT(!configured_, "aura::Processor::Configure(): " + config.name + " is already configured");
  name_ = config.name;
  ProcessorParams params(config);
  doConfigure(params, environment);
  params.RejectUnknown();
  configured_ = true;
}

void Processor::Process(Frame& frame) {
  AURA_ASSERT(configured_, "aura::Processor::Process(): called before Configure()");
  doProcess(frame);
}

void ProcessorRegistry::addFactory(const std::string& name, Factory factory) {
  AURA_ASSERT(factory != nullptr, "aura::ProcessorRegistry::addFactory(): null factory");
  AURA_ASSERT(!contains(name), "aura::ProcessorRegistry::addFactory(): \"" + name + "\" is already registered");
  factories_.emplace(name, std::move(factory));
}

std::unique_ptr<Processor> ProcessorRegistry::create(const ProcessorConfig& config) const {
  auto it = factories_.find(config.name);
  if (it == factories_.end())
    throw ConfigError(config.file, config.line, "Processor.name", config.name,
                      "a known processor: " + joined(names()));
  return it->second();
}

std::vector<std::string> ProcessorRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& [name, factory] : factories_) out.push_back(name);
  return out;
}

}  // namespace aura
