#include "aura/Environment.h"

#include <optional>

#include "aura/Error.h"
#include "aura/Viewport.h"
#include "aura/sdk/Processor.h"
#include "core/cluster/ClusterSession.h"
#include "core/perf/PerformanceMonitor.h"
#include "core/runtime/BuiltinModules.h"
#include "core/runtime/PluginLibraries.h"
#include "core/gl/RenderContext.h"

namespace aura {
namespace {

// Used when aura.cfg has no <Viewport type="default">: the chain a built-in
// module offers (the processors': render, then show or write).
std::optional<ViewportConfig> defaultViewport() {
  for (const BuiltinModule& module : BuiltinModules()) {
    if (module.defaultChain.empty()) continue;
    ViewportConfig v;
    v.type = "default";
    for (const std::string& name : module.defaultChain)
      v.processors.push_back(ProcessorConfig{name, {}, "built-in default", 0});
    return v;
  }
  return std::nullopt;
}

// The %s of <Performance output>: "slave3", "master" or "local".
std::string performanceRole(const std::string& viewportType, const ClusterSession* cluster) {
  if (cluster) return "slave" + std::to_string(cluster->Rank());
  return viewportType == "remote" ? "master" : "local";
}

}  // namespace

Environment::Environment(Config config, const std::string& viewportType, ClusterSession* cluster)
    : config_(std::move(config)),
      cluster_(cluster),
      performance_(std::make_unique<PerformanceMonitor>(config_.performance, performanceRole(viewportType, cluster))),
      plugins_(std::make_unique<PluginLibraries>()),
      registry_(std::make_unique<ProcessorRegistry>()) {
  CheckConfigRules(config_);  // window without glfw, a frame GL cannot allocate: before any GL call
  for (const BuiltinModule& module : BuiltinModules()) module.init(*registry_);
  for (const auto& path : config_.plugins) plugins_->Load(path, config_.file, *registry_);
  ViewportConfig viewport;
  if (const ViewportConfig* v = config_.FindViewport(viewportType)) {
    viewport = *v;
  } else if (const auto fallback = viewportType == "default" ? defaultViewport() : std::nullopt) {
    viewport = *fallback;
  } else {
    throw ConfigError(config_.file.empty() ? "aura.cfg" : config_.file, 0, "Viewport", "",
                      "no <Viewport type=\"" + viewportType + "\"> for this process");
  }
  // Check every name before creating the (slow) GL context.
  for (const auto& p : viewport.processors)
    if (!registry_->contains(p.name)) registry_->create(p);

  context_ = RenderContext::Create(config_);
  context_->MakeCurrent();

  std::vector<std::unique_ptr<Processor>> chain;
  for (const auto& p : viewport.processors) {
    chain.push_back(registry_->create(p));
    chain.back()->Configure(p, *this);
  }
  viewport_ = std::make_unique<Viewport>(viewport.type, std::move(chain));
  if (cluster_ && performance_->Enabled()) cluster_->SetMonitor(performance_.get());
}

Environment::~Environment() {
  // Processors may own GL objects: destroy them while the context lives.
  if (context_) context_->MakeCurrent();
  viewport_.reset();
  context_.reset();
  registry_.reset();
  if (cluster_) cluster_->SetMonitor(nullptr);  // the session outlives the monitor
}

RenderTarget& Environment::Target() { return context_->Target(); }

std::vector<InputEvent> Environment::PollEvents() {
  std::vector<InputEvent> events = context_->PollEvents();
  events.insert(events.end(), queued_.begin(), queued_.end());
  queued_.clear();
  return events;
}

bool Environment::ShouldClose() const { return closeQueued_ || context_->ShouldClose(); }

void Environment::QueueInput(const std::vector<InputEvent>& events) {
  for (const InputEvent& e : events) closeQueued_ = closeQueued_ || e.kind == InputEvent::Kind::Close;
  queued_.insert(queued_.end(), events.begin(), events.end());
}

}  // namespace aura
